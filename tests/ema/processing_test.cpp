// Manifests, head correction, static and key frames, targets, and the RMS evaluation.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <Eigen/Geometry>
#include <cstdio>
#include <random>

#include "ema/critical_sensors.hpp"
#include "ema/evaluate.hpp"
#include "ema/head_correction.hpp"
#include "ema/manifest.hpp"
#include "ema/recording.hpp"
#include "ema_fixture.hpp"
#include "synth/speaker_table.hpp"

namespace fayin::ema {
namespace {

using synth::Pose;
using synth::Sensor;

std::string manifest_path(const std::string& name) { return std::string(::fayin::testing::source_dir()) + "/data/manifests/" + name; }

Manifest project_manifest(const std::string& name) {
  auto m = parse_manifest(testing::read_file(manifest_path(name)), name);
  EXPECT_TRUE(m) << (m ? "" : m.error().message);
  return m ? *m : Manifest{};
}

TEST(Manifest, ProjectManifestsParse) {
  for (const char* name : {"mocha-fsew0.json", "haskins-f01.json", "ag501-greek.json"}) {
    auto m = parse_manifest(testing::read_file(manifest_path(name)), name);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_TRUE(m->head_corrected) << name;
  }
  const Manifest mocha = project_manifest("mocha-fsew0.json");
  EXPECT_EQ(mocha.articulatory_channel[static_cast<std::size_t>(Sensor::tongue_tip)], "tt");
  EXPECT_TRUE(mocha.articulatory_channel[static_cast<std::size_t>(Sensor::left_lip_corner)].empty());
  EXPECT_DOUBLE_EQ(mocha.scale_to_mm, 0.01);
  EXPECT_EQ(mocha.axes[0].sign, -1.0);  // MOCHA x grows posteriorly
}

TEST(Manifest, DefaultIsThePapersAg500Layout) {
  const Manifest m = default_manifest();
  EXPECT_EQ(m.format, FileFormat::ag500_pos);
  EXPECT_EQ(m.sample_rate_hz, 200.0);
  EXPECT_FALSE(m.head_corrected);
  EXPECT_EQ(m.reference_channel, (std::array<std::string, 3>{"1", "2", "3"}));
  int mapped = 0;
  for (const std::string& c : m.articulatory_channel) mapped += c.empty() ? 0 : 1;
  EXPECT_EQ(mapped, 7);
}

TEST(Manifest, ErrorsNameTheProblem) {
  auto unknown = parse_manifest(R"({"format":"mocha-ascii","columns":["a_x"],"channels":{"a":"nose"}})", "m.json");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().message, "ema: m.json: channels: \"a\": \"nose\" is not a sensor role or paper label");
  auto refs = parse_manifest(R"({"format":"ag500-pos","channels":{"8":"T1"}})", "r.json");
  ASSERT_FALSE(refs);
  EXPECT_NE(refs.error().message.find("all three references"), std::string::npos);
  // fuzz/corpus/ema_manifest/regression-number-1e400: nlohmann throws out_of_range, not parse_error, for it.
  auto overflow = parse_manifest(R"({"format": 1e400})", "o.json");
  ASSERT_FALSE(overflow);
  EXPECT_NE(overflow.error().message.find("ema: o.json: expected JSON ("), std::string::npos) << overflow.error().message;
  auto syntax = parse_manifest("{\"format\": ", "s.json");
  ASSERT_FALSE(syntax);
  EXPECT_NE(syntax.error().message.find("ema: s.json: byte "), std::string::npos);
  auto deep = parse_manifest(std::string(100, '[') + std::string(100, ']'), "d.json");
  ASSERT_FALSE(deep);
  EXPECT_NE(deep.error().message.find("nested deeper"), std::string::npos);
}

// A random rotation (any axis, up to 20 degrees) and translation (up to 15 mm).
RigidMotion random_motion(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  RigidMotion m;
  m.rotation = Eigen::AngleAxisd(u(rng) * 20.0 * M_PI / 180.0, axis).toRotationMatrix();
  m.translation = 15.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return m;
}

TEST(HeadCorrection, RecoversKnownRandomRigidMotionsOfRealData) {
  FAYIN_REQUIRE_SHARED_EMA();
  // The AG501 sweep is already head-corrected; its two head sensors HL, HR plus a point rigidly attached to
  // the head frame (60 mm anterior of their midpoint) are the three references.
  Manifest m = project_manifest("ag501-greek.json");
  auto raw = read_raw(m, (testing::shared_ema() / "ag501-greek" / "0021.pos").string());
  ASSERT_TRUE(raw) << raw.error().message;
  auto mapped = map_channels(m, *raw, "0021.pos");
  ASSERT_TRUE(mapped) << mapped.error().message;
  const std::size_t frames = mapped->articulatory.size();
  std::vector<ReferencePose> refs(frames);
  const RawChannel* hl = raw->find("1");
  const RawChannel* hr = raw->find("2");
  for (std::size_t f = 0; f < frames; ++f) {
    refs[f].row(0) = hl->xyz.row(static_cast<Eigen::Index>(f));
    refs[f].row(1) = hr->xyz.row(static_cast<Eigen::Index>(f));
    refs[f].row(2) = 0.5 * (refs[f].row(0) + refs[f].row(1)) + Eigen::RowVector3d(60.0, 0.0, 0.0);
  }
  // Static stretch: the first 500 frames (2 s of silence before the first tag at 2.182 s), unmoved.
  constexpr std::size_t kStatic = 500;
  ReferencePose static_refs = ReferencePose::Zero();
  for (std::size_t f = 0; f < kStatic; ++f) static_refs += refs[f];
  static_refs /= static_cast<double>(kStatic);

  std::vector<Pose> original = mapped->articulatory;
  std::vector<ReferencePose> original_refs = refs;
  ASSERT_TRUE(head_correct(original, original_refs, static_refs, "original"));

  std::mt19937 rng(20240613);
  std::vector<Pose> moved = mapped->articulatory;
  std::vector<ReferencePose> moved_refs = refs;
  double largest_motion_mm = 0;
  for (std::size_t f = kStatic; f < frames; ++f) {
    const RigidMotion motion = random_motion(rng);
    const Pose before = moved[f];
    moved[f] = apply(motion, moved[f]);
    moved_refs[f] = apply(motion, moved_refs[f]);
    largest_motion_mm = std::max(largest_motion_mm, (moved[f] - before).cwiseAbs().maxCoeff());
  }
  ASSERT_GT(largest_motion_mm, 10.0);  // the motions are large enough to matter
  ASSERT_TRUE(head_correct(moved, moved_refs, static_refs, "moved"));
  double worst_mm = 0;
  for (std::size_t f = 0; f < frames; ++f) worst_mm = std::max(worst_mm, (moved[f] - original[f]).cwiseAbs().maxCoeff());
  EXPECT_LT(worst_mm, 0.01);
}

TEST(HeadCorrection, RejectsCollinearReferences) {
  std::vector<Pose> poses(1, Pose::Zero());
  ReferencePose line;
  line << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  std::vector<ReferencePose> refs{line};
  auto ok = head_correct(poses, refs, line, "line.pos");
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("ema: line.pos: frame 0: reference sensors are (nearly) collinear"), std::string::npos);
}

TEST(KeyFrames, KeyFrameIsFarthestFromStaticOverPresentSensors) {
  std::vector<Pose> frames(5, Pose::Zero());
  frames[1](0, 0) = 2.0;
  frames[3](0, 2) = -3.0;                                          // farthest among present sensors
  frames[2](static_cast<int>(Sensor::left_lip_corner), 0) = 50.0;  // absent sensor: ignored
  SensorMask present{};
  present[0] = true;
  EXPECT_EQ(key_frame(frames, present, Pose::Zero(), 0, 5), 3u);
  EXPECT_EQ(key_frame(frames, present, Pose::Zero(), 0, 3), 1u);
}

TEST(KeyFrames, TokensAveragedWithSpread) {
  Manifest m;
  Recording r;
  r.name = "u";
  r.sample_rate_hz = 100;
  r.present.fill(true);
  r.position_mm.assign(30, Pose::Zero());
  r.position_mm[5](0, 0) = 2.0;
  r.position_mm[15](0, 0) = 4.0;
  r.phones = {{"sil", 0.0, 0.03}, {"a", 0.03, 0.1}, {"b", 0.1, 0.12}, {"a", 0.12, 0.2}};
  r.phones[1].key_s = 0.05;
  r.phones[2].key_s = 0.11;
  r.phones[3].key_s = 0.15;
  const synth::Speaker s = build_speaker("x", "x", {r}, m, "");
  ASSERT_EQ(s.targets.count("a"), 1u);
  EXPECT_EQ(s.targets.at("a").tokens, 2);
  EXPECT_DOUBLE_EQ(s.targets.at("a").displacement_mm(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(s.targets.at("a").spread_mm(0, 0), 1.0);
  EXPECT_EQ(s.targets.at("b").tokens, 1);
  EXPECT_EQ(s.targets.count("sil"), 0u);
  // Key fractions: a's tokens key at (0.05 - 0.03) / 0.07 and (0.15 - 0.12) / 0.08; b's at the midpoint.
  EXPECT_NEAR(s.targets.at("a").key_fraction, 0.5 * (0.02 / 0.07 + 0.03 / 0.08), 1e-12);
  EXPECT_NEAR(s.targets.at("b").key_fraction, 0.5, 1e-12);
}

TEST(Import, MochaRecordingInHeadFrame) {
  FAYIN_REQUIRE_SHARED_EMA();
  const Manifest m = project_manifest("mocha-fsew0.json");
  auto r = load_recording(m, (testing::shared_ema() / "mocha-timit-fsew0" / "fsew0_001.ema").string());
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->frame_count(), 966u);
  EXPECT_DOUBLE_EQ(r->sample_rate_hz, 500.0);
  EXPECT_FALSE(r->present[static_cast<std::size_t>(Sensor::right_lip_corner)]);
  EXPECT_TRUE(r->present[static_cast<std::size_t>(Sensor::tongue_tip)]);
  // Static interval = the leading 0-0.25 s silence; upper lip in front of the incisor (x anterior > 0).
  EXPECT_DOUBLE_EQ(r->static_interval_s[1], 0.25);
  EXPECT_GT(r->static_mm(static_cast<int>(Sensor::upper_lip), 0), 5.0);
  EXPECT_LT(r->static_mm(static_cast<int>(Sensor::tongue_root), 0), -30.0);  // td behind the incisor
  EXPECT_EQ(r->static_mm(static_cast<int>(Sensor::tongue_tip), 1), 0.0);     // 2-D: no lateral axis
  int keyed = 0;
  for (const Segment& s : r->phones) {
    if (std::isnan(s.key_s)) continue;
    ++keyed;
    EXPECT_GE(s.key_s, s.start_s - 1e-9);
    EXPECT_LE(s.key_s, s.end_s + 1e-9);
  }
  EXPECT_EQ(keyed, 14);  // 18 labels minus sil, breath, sil, sil
}

TEST(Import, MissingLabelFileNamesIt) {
  FAYIN_REQUIRE_SHARED_EMA();
  Manifest m = project_manifest("mocha-fsew0.json");
  m.label_suffix = ".nolab";
  auto r = load_recording(m, (testing::shared_ema() / "mocha-timit-fsew0" / "fsew0_001.ema").string());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("fsew0_001.nolab: cannot open (the label file of fsew0_001.ema)"), std::string::npos)
      << r.error().message;
}

TEST(Evaluate, RecordingThatIsItsOwnSynthesisHasZeroRms) {
  FAYIN_REQUIRE_SHARED_EMA();
  const Manifest m = project_manifest("haskins-f01.json");
  auto r = load_recording(m, (testing::shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat").string());
  ASSERT_TRUE(r) << r.error().message;
  const synth::Speaker speaker = build_speaker("f01", "f01", {*r}, m, "");
  for (synth::Model model : {synth::Model::paper, synth::Model::cm}) {
    auto ev = evaluate({*r}, speaker, model, {}, Protocol::in_sample);
    ASSERT_TRUE(ev) << ev.error().message;
    EXPECT_GT(ev->mean_mm, 0.3);  // real movement is not the model
    Recording synthetic = *r;
    for (std::size_t f = 0; f < synthetic.frame_count(); ++f) synthetic.position_mm[f] = r->static_mm + ev->predicted_mm[0][f];
    auto self = evaluate({synthetic}, speaker, model, {}, Protocol::in_sample);
    ASSERT_TRUE(self);
    EXPECT_LT(self->mean_mm, 1e-9);
    EXPECT_LT(self->cell_max_mm, 1e-9);
  }
}

// Haskins F01 and the speaker built from it alone.
struct F01 {
  Recording recording;
  synth::Speaker speaker;
};

std::optional<F01> load_f01() {
  const Manifest m = project_manifest("haskins-f01.json");
  auto r = load_recording(m, (testing::shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat").string());
  if (!r) return std::nullopt;
  return F01{*r, build_speaker("f01", "f01", {*r}, m, "")};
}

class EvaluateF01 : public ::testing::Test {
 protected:
  void SetUp() override {
    FAYIN_REQUIRE_SHARED_EMA();
    auto loaded = load_f01();
    ASSERT_TRUE(loaded);
    f01_ = std::move(*loaded);
  }

  F01 f01_;
};

TEST_F(EvaluateF01, FittedIsScoredOnHeldOutSegmentsOnlyAndSaysSo) {
  const Recording* r = &f01_.recording;
  const synth::Speaker& speaker = f01_.speaker;
  auto ev = evaluate({*r}, speaker, synth::Model::fitted, {}, Protocol::held_out);
  ASSERT_TRUE(ev) << ev.error().message;
  EXPECT_NE(ev->split.find("2-fold by phone"), std::string::npos);
  EXPECT_NE(ev->split.find("targets and key fractions from the training segments only"), std::string::npos);
  EXPECT_EQ(ev->folds.size(), 2u);  // one speaker and parameter set per fold
  EXPECT_GT(ev->mean_mm, 0.0);
  EXPECT_LT(ev->mean_mm, 10.0);
  // Phones met only in held-out segments are listed and their frames left out.
  EXPECT_FALSE(ev->unscored.empty());
  EXPECT_GT(ev->unscored_frames, 0u);
  EXPECT_LT(ev->utterances[0].frames, r->frame_count());
  EXPECT_FALSE(evaluate({*r}, speaker, synth::Model::fitted, {}, Protocol::in_sample)) << "fitted in sample is refused";
}

// Perturbing what a fold holds out must not change anything that fold learned: its targets, its rest frame, its key
// fractions, its fitted dominance and fitted targets. The other fold trains on the perturbed data, so it must change
// (the test could fail).
void expect_fold_unchanged(const Fold& a, const Fold& b) {
  ASSERT_EQ(a.speaker.targets.size(), b.speaker.targets.size());
  for (const auto& [phone, t] : a.speaker.targets) {
    ASSERT_TRUE(b.speaker.targets.contains(phone)) << phone;
    EXPECT_TRUE(t.displacement_mm.isApprox(b.speaker.targets.at(phone).displacement_mm, 1e-12)) << phone;
  }
  EXPECT_TRUE(a.speaker.rest_mm.isApprox(b.speaker.rest_mm, 1e-12));
  EXPECT_EQ(a.key_fraction, b.key_fraction);
  EXPECT_TRUE(a.fitted.log_rate_before.isApprox(b.fitted.log_rate_before, 1e-12));
  EXPECT_TRUE(a.fitted.log_rate_after.isApprox(b.fitted.log_rate_after, 1e-12));
  ASSERT_EQ(a.fitted.alpha.size(), b.fitted.alpha.size());
  for (const auto& [phone, alpha] : a.fitted.alpha) EXPECT_TRUE(alpha.isApprox(b.fitted.alpha.at(phone), 1e-12)) << phone;
  ASSERT_EQ(a.fitted.target_mm.size(), b.fitted.target_mm.size());
  for (const auto& [phone, t] : a.fitted.target_mm) EXPECT_TRUE(t.isApprox(b.fitted.target_mm.at(phone), 1e-12)) << phone;
}

bool targets_equal(const Fold& a, const Fold& b) {
  for (const auto& [phone, t] : a.speaker.targets)
    if (!b.speaker.targets.contains(phone) || !t.displacement_mm.isApprox(b.speaker.targets.at(phone).displacement_mm, 1e-12)) return false;
  return true;
}

TEST_F(EvaluateF01, AFittedFoldLearnsNothingFromTheRecordingItHoldsOut) {
  const Recording* r = &f01_.recording;
  const synth::Speaker& speaker = f01_.speaker;
  Recording other = *r;
  other.name = "copy";
  // Two recordings: leave-one-recording-out; fold 0 holds out recording 0 entirely.
  auto ev = evaluate({*r, other}, speaker, synth::Model::fitted, {}, Protocol::held_out);
  ASSERT_TRUE(ev) << ev.error().message;
  Recording perturbed = *r;
  for (Pose& p : perturbed.position_mm) p.array() += 7.5;  // every frame of fold 0, mm
  perturbed.static_mm.array() += 7.5;
  auto moved = evaluate({perturbed, other}, speaker, synth::Model::fitted, {}, Protocol::held_out);
  ASSERT_TRUE(moved) << moved.error().message;
  ASSERT_EQ(ev->folds.size(), 2u);
  ASSERT_EQ(moved->folds.size(), 2u);
  expect_fold_unchanged(ev->folds[0], moved->folds[0]);
  EXPECT_FALSE(ev->folds[1].speaker.rest_mm.isApprox(moved->folds[1].speaker.rest_mm, 1e-12));
  EXPECT_NE(ev->split.find("leave-one-recording-out; per fold targets, rest frame and key fractions"), std::string::npos);
}

TEST_F(EvaluateF01, AFittedFoldLearnsNothingFromTheSegmentsItHoldsOut) {
  const Recording* r = &f01_.recording;
  const synth::Speaker& speaker = f01_.speaker;
  for (const SegmentSplit how : {SegmentSplit::by_phone, SegmentSplit::alternate}) {
    SCOPED_TRACE(std::string(to_string(how)));
    auto ev = evaluate({*r}, speaker, synth::Model::fitted, {}, Protocol::held_out, Reference::none, how);
    ASSERT_TRUE(ev) << ev.error().message;
    ASSERT_EQ(ev->segment_fold.size(), 1u);
    const std::vector<int>& fold_of = ev->segment_fold[0];
    // Move every frame fold 1 holds out (its segments and the silence after them) and its segments' key times.
    const synth::Timeline timeline = timeline_of(*r);
    ASSERT_EQ(fold_of.size(), timeline.phonemes.size());
    Recording perturbed = *r;
    std::size_t moved_frames = 0;
    for (std::size_t f = 0; f < r->frame_count(); ++f) {
      std::size_t segment = 0;
      for (std::size_t p = 0; p < timeline.phonemes.size(); ++p)
        if (timeline.phonemes[p].start_s <= r->time_s(f)) segment = p;
      if (fold_of[segment] == 1) {
        perturbed.position_mm[f].array() += 7.5;
        ++moved_frames;
      }
    }
    std::size_t speech = 0;
    for (Segment& s : perturbed.phones) {
      if (std::isnan(s.key_s) || !(s.end_s > s.start_s)) continue;
      if (fold_of[speech++] == 1) s.key_s = s.start_s + 0.9 * (s.end_s - s.start_s);
    }
    ASSERT_GT(moved_frames, 50u);
    auto moved = evaluate({perturbed}, speaker, synth::Model::fitted, {}, Protocol::held_out, Reference::none, how);
    ASSERT_TRUE(moved) << moved.error().message;
    ASSERT_EQ(moved->folds.size(), 2u);
    expect_fold_unchanged(ev->folds[1], moved->folds[1]);
    EXPECT_FALSE(targets_equal(ev->folds[0], moved->folds[0])) << "fold 0 trains on fold 1's segments";
    EXPECT_NE(ev->folds[0].key_fraction, moved->folds[0].key_fraction);
  }
}

// Import gives each ARPAbet phone its place's critical sensors (data/phone_sets/arpabet.tsv); cm held out scores
// better with them than with dominance 1 on every sensor, the imported speakers' dominance before.
TEST_F(EvaluateF01, ImportedPhonesHoldTheirPlacesCriticalSensors) {
  const synth::Speaker& speaker = f01_.speaker;
  const synth::PerSensor b = speaker.targets.at("B").dominance;
  EXPECT_EQ(b(static_cast<int>(Sensor::lower_lip)), 1.0);
  EXPECT_EQ(b(static_cast<int>(Sensor::tongue_tip)), kImportedNonCriticalDominance);
  EXPECT_EQ(speaker.targets.at("S").dominance(static_cast<int>(Sensor::tongue_tip)), 1.0);
  EXPECT_EQ(speaker.targets.at("UW1").dominance(static_cast<int>(Sensor::upper_lip)), 1.0);
  synth::Speaker all_critical = speaker;
  for (auto& [phone, t] : all_critical.targets) t.dominance.setOnes();
  auto with = evaluate({f01_.recording}, speaker, synth::Model::cm, {}, Protocol::held_out);
  auto without = evaluate({f01_.recording}, all_critical, synth::Model::cm, {}, Protocol::held_out);
  ASSERT_TRUE(with && without);
  EXPECT_LT(with->mean_mm, without->mean_mm - 0.1);
}

// kImportedNonCriticalDominance was chosen leave one speaker out: F01's fitted held out scores lower with it than with
// the default speaker's 0.35 (and so did fsew0's, docs/ema.md). Were the choice reversed, this fails.
TEST_F(EvaluateF01, FittedScoresLowerWithTheImportedNonCriticalDominanceThanTheDefaultSpeakers) {
  const synth::Speaker& speaker = f01_.speaker;
  synth::Speaker default_value = speaker;
  for (auto& [phone, t] : default_value.targets)
    for (int s = 0; s < synth::kSensorCount; ++s)
      if (t.dominance(s) == kImportedNonCriticalDominance) t.dominance(s) = synth::kNonCriticalDominance;
  auto imported = evaluate({f01_.recording}, speaker, synth::Model::fitted, {}, Protocol::held_out);
  auto with_default = evaluate({f01_.recording}, default_value, synth::Model::fitted, {}, Protocol::held_out);
  ASSERT_TRUE(imported && with_default);
  std::printf("F01 fitted held out by phone: %.3f mm (non-critical %.2f), %.3f mm (%.2f)\n", imported->mean_mm,
              kImportedNonCriticalDominance, with_default->mean_mm, synth::kNonCriticalDominance);
  EXPECT_LT(imported->mean_mm, with_default->mean_mm);
}

// A held-out phone with no training token has no target: it is left out of the blend in the fold that holds it out
// (dominance 0), and keeps its critical sensors in the fold that trains on it.
TEST_F(EvaluateF01, APhoneWithNoTrainingTokenIsLeftOutOfTheBlend) {
  auto ev = evaluate({f01_.recording}, f01_.speaker, synth::Model::cm, {}, Protocol::held_out);
  ASSERT_TRUE(ev);
  ASSERT_EQ(ev->folds.size(), 2u);
  int left_out = 0;
  for (const Fold& fold : ev->folds) {
    const synth::PerSensor& b = fold.speaker.targets.at("B").dominance;
    if (b.isZero()) {
      ++left_out;
      EXPECT_TRUE(fold.speaker.targets.at("B").displacement_mm.isZero());
    } else {
      EXPECT_EQ(b, f01_.speaker.targets.at("B").dominance);
    }
  }
  EXPECT_EQ(left_out, 1);
}

// By phone, every phone met twice or more has a token in each fold, so none of them goes unscored; the alternate split
// leaves F01's K and L (both tokens even-numbered) unscored.
TEST_F(EvaluateF01, TheByPhoneSplitScoresEveryPhoneMetTwice) {
  const Recording& r = f01_.recording;
  auto by_phone = evaluate({r}, f01_.speaker, synth::Model::cm, {}, Protocol::held_out);
  auto alternate = evaluate({r}, f01_.speaker, synth::Model::cm, {}, Protocol::held_out, Reference::none, SegmentSplit::alternate);
  ASSERT_TRUE(by_phone && alternate);
  std::map<std::string, int> tokens;
  for (const synth::TimedPhoneme& p : timeline_of(r).phonemes) ++tokens[p.phoneme];
  for (const std::string& u : by_phone->unscored) {
    const std::string phone = u.substr(0, u.find(' '));
    EXPECT_EQ(tokens.at(phone), 1) << u;
  }
  EXPECT_NE(std::ranges::find(alternate->unscored, "K (2 segments)"), alternate->unscored.end());
  EXPECT_GT(by_phone->utterances[0].frames, alternate->utterances[0].frames);
  EXPECT_GT(by_phone->utterances[0].speech_frames, alternate->utterances[0].speech_frames);
  EXPECT_LT(by_phone->utterances[0].speech_frames, by_phone->utterances[0].frames);
  EXPECT_NE(by_phone->split.find("2-fold by phone"), std::string::npos);
  EXPECT_NE(alternate->split.find("2-fold over alternate speech segments"), std::string::npos);
}

// The references are scored on the model's folds and frames: rest predicts no movement, own-key-poses gives cm every
// segment's own recorded key pose and key time. They bracket cm on F01: rest worst, own key poses best.
TEST_F(EvaluateF01, ReferencesAreScoredOnTheModelsFramesAndBracketIt) {
  const Recording& r = f01_.recording;
  const synth::Speaker& speaker = f01_.speaker;
  auto cm = evaluate({r}, speaker, synth::Model::cm, {}, Protocol::held_out);
  auto rest = evaluate({r}, speaker, synth::Model::cm, {}, Protocol::held_out, Reference::rest);
  auto own = evaluate({r}, speaker, synth::Model::cm, {}, Protocol::held_out, Reference::own_key_poses);
  ASSERT_TRUE(cm && rest && own);
  EXPECT_EQ(rest->utterances[0].frames, cm->utterances[0].frames);
  EXPECT_EQ(own->utterances[0].frames, cm->utterances[0].frames);
  EXPECT_EQ(own->unscored, cm->unscored);
  for (const synth::Pose& p : rest->predicted_mm[0]) EXPECT_EQ(p, synth::Pose::Zero());
  const synth::Timeline recorded = timeline_of(r);
  for (std::size_t p = 0; p < recorded.phonemes.size(); ++p)
    EXPECT_EQ(own->timelines[0].phonemes[p].key_s, recorded.phonemes[p].key_s) << "segment " << p;
  EXPECT_NE(own->split.find("reference own-key-poses"), std::string::npos);
  EXPECT_GT(rest->mean_mm, cm->mean_mm);
  EXPECT_LT(own->mean_mm, cm->mean_mm);
  EXPECT_FALSE(evaluate({r}, speaker, synth::Model::cm, {}, Protocol::in_sample, Reference::rest)) << "a reference in sample is refused";
  EXPECT_FALSE(evaluate({r}, speaker, synth::Model::fitted, {}, Protocol::held_out, Reference::own_key_poses))
      << "fitted solves its own targets";
}

TEST(Import, Ag501TongueCoilsMappedFrontToBack) {
  FAYIN_REQUIRE_SHARED_EMA();
  const Manifest m = project_manifest("ag501-greek.json");
  auto r = load_recording(m, (testing::shared_ema() / "ag501-greek" / "0021.pos").string());
  ASSERT_TRUE(r) << r.error().message;
  // x is anterior: tip in front of body in front of root at rest.
  const double tip = r->static_mm(static_cast<int>(Sensor::tongue_tip), 0);
  const double body = r->static_mm(static_cast<int>(Sensor::tongue_body), 0);
  const double root = r->static_mm(static_cast<int>(Sensor::tongue_root), 0);
  EXPECT_GT(tip, body);
  EXPECT_GT(body, root);
}

}  // namespace
}  // namespace fayin::ema
