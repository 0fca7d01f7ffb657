#pragma once
// A fresh migrated store in a temporary directory per test with PerceptionTests over it, staff users inserted
// directly (argon2 is tested in tests/auth), and a speaker "lab" with imported recordings, saved the way the
// importer saves them (store::save_imported_speaker).
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ema/recording.hpp"
#include "perception/tests.hpp"
#include "store/default_speaker.hpp"
#include "store/recordings.hpp"
#include "support/store_fixture.hpp"

namespace fayin::perception {

using testing::kT0;

// A recording of a few frames with the given word labels.
inline ema::Recording recording(const std::string& name, const std::vector<std::string>& words) {
  ema::Recording r;
  r.name = name;
  r.source = name + ".pos";
  r.sample_rate_hz = 100;
  r.t0_s = 0;
  r.present.fill(true);
  for (int f = 0; f < 10; ++f) r.position_mm.push_back(synth::Pose::Constant(1.0 + 0.1 * f));
  r.static_mm = synth::Pose::Constant(1.0);
  r.static_interval_s = {0.0, 0.02};
  double t = 0;
  for (const std::string& w : words) {
    r.words.push_back({w, t, t + 0.02});
    t += 0.02;
  }
  r.phones = {{"sil", 0.0, 0.02}};
  return r;
}

class PerceptionStoreTest : public testing::StoreFixture {
 protected:
  void SetUp() override {
    StoreFixture::SetUp();
    if (HasFatalFailure()) return;
    tests_.emplace(db());
  }
  void TearDown() override {
    tests_.reset();
    StoreFixture::TearDown();
  }
  PerceptionTests& tests() { return *tests_; }

  std::int64_t staff(std::string_view name, std::string_view role = "rater", bool disabled = false) {
    return insert_staff(name, role, disabled);
  }

  std::int64_t child(std::string_view name) {
    auto stmt = db().prepare("INSERT INTO users (name, role, created_s) VALUES (?1, 'child', ?2) RETURNING id");
    EXPECT_TRUE(stmt.has_value());
    auto row = stmt->bind(1, name).bind(2, kT0).step();
    EXPECT_TRUE(row.has_value() && *row);
    const std::int64_t id = stmt->integer(0);
    EXPECT_TRUE(stmt->run().has_value());
    return id;
  }

  // The speaker "lab": the default speaker's targets, with recordings.
  void import_lab(const std::vector<ema::Recording>& recordings) {
    auto speaker = store::default_speaker();
    ASSERT_TRUE(speaker.has_value()) << speaker.error().message;
    speaker->id = "lab";
    speaker->name = "Lab";
    speaker->provenance = synth::Provenance::recording;
    auto saved = store::save_imported_speaker(db(), *speaker, "mandarin", recordings, "test session");
    ASSERT_TRUE(saved.has_value()) << saved.error().message;
  }

  std::optional<PerceptionTests> tests_;
};

}  // namespace fayin::perception
