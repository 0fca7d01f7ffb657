#include "support/paths.hpp"

#include <filesystem>

namespace fayin::testing {

const std::string& source_dir() {
  static const std::string dir = FAYIN_TEST_SOURCE_DIR;
  return dir;
}

const std::string& shared_dir() {
  static const std::string dir = FAYIN_TEST_SHARED_DIR;
  return dir;
}

const std::string& fayin_binary() {
  static const std::string path = FAYIN_TEST_BINARY;
  return path;
}

std::string build_scratch_dir() { return std::filesystem::path(fayin_binary()).parent_path().string(); }

}  // namespace fayin::testing
