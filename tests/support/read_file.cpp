#include "support/read_file.hpp"

#include <fstream>
#include <iterator>

namespace fayin::testing {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace fayin::testing
