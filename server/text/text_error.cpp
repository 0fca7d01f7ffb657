#include "text/text_error.hpp"

namespace fayin::text {

std::string format_error(const TextError& error) {
  return "text: \"" + error.token + "\" at column " + std::to_string(error.column) + ": " + error.message;
}

}  // namespace fayin::text
