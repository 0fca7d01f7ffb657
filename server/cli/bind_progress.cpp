#include "cli/bind_progress.hpp"

#include <fmt/format.h>

#include <ostream>

namespace fayin::cli {

deform::BindProgress bind_progress(std::ostream& err) {
  return [&err](std::string_view part, std::size_t done, std::size_t total) {
    err << fmt::format("\rfayin: binding {} weights: {}/{} vertices", part, done, total) << (done == total ? "\n" : "") << std::flush;
  };
}

}  // namespace fayin::cli
