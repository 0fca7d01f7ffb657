// Imported speakers and recordings in the store: round trip, English phone ids, idempotent re-import, and
// nothing half-imported when a write fails.
#include <gtest/gtest.h>

#include "ema/recording.hpp"
#include "embedded.hpp"
#include "store/default_speaker.hpp"
#include "store/recordings.hpp"
#include "store/speakers.hpp"

namespace fayin::store {
namespace {

using synth::Pose;

ema::Recording small_recording(const std::string& name) {
  ema::Recording r;
  r.name = name;
  r.source = name + ".ema";
  r.sample_rate_hz = 100;
  r.t0_s = 0.005;
  r.present.fill(true);
  r.present[static_cast<std::size_t>(synth::Sensor::right_lip_corner)] = false;
  for (int f = 0; f < 20; ++f) {
    Pose p = Pose::Constant(1.5);
    p(0, 0) += 0.25 * f;
    p.row(static_cast<int>(synth::Sensor::right_lip_corner)).setZero();
    r.position_mm.push_back(p);
  }
  r.static_mm = Pose::Constant(1.5);
  r.static_mm.row(static_cast<int>(synth::Sensor::right_lip_corner)).setZero();
  r.static_interval_s = {0.0, 0.05};
  r.phones = {{"sil", 0.0, 0.05}, {"AH0", 0.05, 0.12}, {"DH", 0.12, 0.2}};
  r.phones[1].key_s = 0.095;
  r.phones[2].key_s = 0.195;
  r.words = {{"the", 0.05, 0.2}};
  return r;
}

synth::Speaker english_speaker() {
  synth::Speaker s;
  s.id = "f01";
  s.name = "F01";
  s.provenance = synth::Provenance::recording;
  s.targets["AH0"].displacement_mm(0, 0) = 1.25;
  s.targets["AH0"].tokens = 1;
  s.targets["AH0"].provenance = synth::Provenance::recording;
  s.targets["DH"].tokens = 2;
  return s;
}

int count(Database& db, const std::string& table) {
  auto st = db.prepare("SELECT count(*) FROM " + table);
  EXPECT_TRUE(st);
  (void)st->step();
  return static_cast<int>(st->integer(0));
}

TEST(RecordingsStore, RoundTripWithEnglishPhones) {
  auto db = open_store(":memory:");
  ASSERT_TRUE(db) << db.error().message;
  const ema::Recording rec = small_recording("u1");
  ASSERT_TRUE(save_imported_speaker(*db, english_speaker(), "arpabet", {rec}, "test"));
  auto speaker = load_speaker(*db, "f01");
  ASSERT_TRUE(speaker) << speaker.error().message;
  EXPECT_EQ(speaker->targets.count("AH0"), 1u);  // not a Mandarin phoneme: allowed by 002
  EXPECT_DOUBLE_EQ(speaker->targets.at("AH0").displacement_mm(0, 0), 1.25);
  EXPECT_EQ(*speaker_phone_set(*db, "f01"), "arpabet");
  auto loaded = load_recordings(*db, "f01");
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_EQ(loaded->size(), 1u);
  const ema::Recording& r = loaded->front();
  EXPECT_EQ(r.name, "u1");
  EXPECT_EQ(r.present, rec.present);
  EXPECT_DOUBLE_EQ(r.t0_s, 0.005);
  ASSERT_EQ(r.frame_count(), rec.frame_count());
  for (std::size_t f = 0; f < r.frame_count(); ++f) EXPECT_EQ(r.position_mm[f], rec.position_mm[f]) << f;
  EXPECT_EQ(r.static_mm, rec.static_mm);
  ASSERT_EQ(r.phones.size(), 3u);
  EXPECT_TRUE(std::isnan(r.phones[0].key_s));
  EXPECT_DOUBLE_EQ(r.phones[1].key_s, 0.095);
  ASSERT_EQ(r.words.size(), 1u);
  EXPECT_EQ(r.words[0].label, "the");
  // The default speaker is untouched and still Mandarin.
  EXPECT_EQ(*speaker_phone_set(*db, "default"), "mandarin");
}

TEST(RecordingsStore, ReimportIsIdempotent) {
  auto db = open_store(":memory:");
  ASSERT_TRUE(db);
  const std::vector<ema::Recording> recs = {small_recording("u1"), small_recording("u2")};
  ASSERT_TRUE(save_imported_speaker(*db, english_speaker(), "arpabet", recs, "test"));
  const int frames = count(*db, "recording_frames"), labels = count(*db, "recording_labels"), targets = count(*db, "phoneme_targets");
  EXPECT_EQ(frames, 2 * 20 * 6);
  ASSERT_TRUE(save_imported_speaker(*db, english_speaker(), "arpabet", recs, "test"));
  EXPECT_EQ(count(*db, "recording_frames"), frames);
  EXPECT_EQ(count(*db, "recording_labels"), labels);
  EXPECT_EQ(count(*db, "phoneme_targets"), targets);
  EXPECT_EQ(count(*db, "recordings"), 2);
}

TEST(RecordingsStore, FailedImportLeavesPreviousState) {
  auto db = open_store(":memory:");
  ASSERT_TRUE(db);
  ASSERT_TRUE(save_imported_speaker(*db, english_speaker(), "arpabet", {small_recording("u1")}, "test"));
  const int frames = count(*db, "recording_frames");
  // The second recording violates a constraint (a label ending before it starts) after the speaker, its
  // targets and the first recording were written: all of it must roll back.
  ema::Recording broken = small_recording("u3");
  broken.phones[2].end_s = 0.0;
  auto failed = save_imported_speaker(*db, english_speaker(), "arpabet", {small_recording("u2"), broken}, "test");
  ASSERT_FALSE(failed);
  EXPECT_NE(failed.error().message.find("recording u3"), std::string::npos) << failed.error().message;
  EXPECT_EQ(count(*db, "recording_frames"), frames);
  auto loaded = load_recordings(*db, "f01");
  ASSERT_TRUE(loaded);
  ASSERT_EQ(loaded->size(), 1u);
  EXPECT_EQ(loaded->front().name, "u1");
}

TEST(RecordingsStore, LoadRejectsAMissingFrameRow) {
  auto db = open_store(":memory:");
  ASSERT_TRUE(db);
  ASSERT_TRUE(save_imported_speaker(*db, english_speaker(), "arpabet", {small_recording("u1")}, "test"));
  ASSERT_TRUE(load_recordings(*db, "f01"));
  const int rows = count(*db, "recording_frames");
  // Drop one (frame, sensor) row: the frame would silently read as the origin.
  ASSERT_TRUE(db->exec("DELETE FROM recording_frames WHERE frame = 1 AND sensor = (SELECT min(sensor) FROM recording_frames)"));
  ASSERT_EQ(count(*db, "recording_frames"), rows - 1);
  auto loaded = load_recordings(*db, "f01");
  ASSERT_FALSE(loaded);
  EXPECT_NE(loaded.error().message.find("store: recording u1: "), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("frame rows, expected"), std::string::npos) << loaded.error().message;
}

}  // namespace
}  // namespace fayin::store
