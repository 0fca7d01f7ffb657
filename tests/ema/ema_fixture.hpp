#pragma once
// Paths into ../shared/ema and the skip every test that needs it takes when it is absent.
#include <gtest/gtest.h>
#include "support/paths.hpp"
#include "support/read_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fayin::testing {

inline std::filesystem::path shared_ema() { return std::filesystem::path(::fayin::testing::shared_dir()) / "ema"; }

inline bool have_shared_ema() { return std::filesystem::exists(shared_ema() / "artk-format-fixtures" / "ag500.pos"); }

}  // namespace fayin::testing

#define FAYIN_REQUIRE_SHARED_EMA()                                                                       \
  do {                                                                                                   \
    if (!::fayin::testing::have_shared_ema())                                                            \
      GTEST_SKIP() << "needs ../shared/ema (" << ::fayin::testing::shared_dir() << "), which is absent"; \
  } while (0)
