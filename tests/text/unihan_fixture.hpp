#pragma once
// Tests that read Debian's Unihan file derive their fixture from WithUnihan; they skip, saying why,
// when the file is absent. The dictionary is the front end's default one, loaded once per test binary.
#include <gtest/gtest.h>

#include <filesystem>

#include "text/hanzi.hpp"

namespace fayin::text {

class WithUnihan : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kUnihanReadingsPath)) {
      GTEST_SKIP() << "needs " << kUnihanReadingsPath << " (Debian package unicode-data)";
    }
    const auto loaded = default_hanzi_dictionary();
    ASSERT_TRUE(loaded) << loaded.error();
    unihan_ = *loaded;
  }

  const HanziDictionary* unihan_ = nullptr;
};

}  // namespace fayin::text
