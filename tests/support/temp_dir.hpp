#pragma once
// A fixture whose every test starts in a fresh, empty directory of its own, removed again after the test:
// <tmp>/fayin_<suite>_<test>_<pid>, so that tests run in parallel (ctest -j, other clones) never share one.
#include <gtest/gtest.h>

#include <filesystem>

namespace fayin::testing {

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  std::filesystem::path dir_;
};

}  // namespace fayin::testing
