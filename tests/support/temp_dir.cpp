#include "support/temp_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace fayin::testing {

void TempDirTest::SetUp() {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("fayin_") + test->test_suite_name() + "_" + test->name() + "_" + std::to_string(::getpid());
  std::replace(name.begin(), name.end(), '/', '_');  // a parameterised suite or test is named "prefix/name"
  dir_ = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

void TempDirTest::TearDown() { std::filesystem::remove_all(dir_); }

}  // namespace fayin::testing
