// Properties of the blend (eq. 4) on the default speaker: trajectories are finite and continuous; an
// isolated phoneme under cm reaches its target at its key time; a bilabial keeps the lips while the
// tongue anticipates the vowel; the paper's texts all synthesize.
#include "synth/synthesize.hpp"

#include <gtest/gtest.h>

#include "store/default_speaker.hpp"
#include "synth/default_timing.hpp"
#include "text/front_end.hpp"
#include "text/phoneme.hpp"

namespace fayin::synth {
namespace {

const Speaker& speaker() {
  static const Speaker s = *store::default_speaker();
  return s;
}

Timeline timeline_of(std::string_view text) {
  auto syllables = text::parse_text(text, nullptr);
  EXPECT_TRUE(syllables.has_value()) << text;
  return default_timeline(*syllables);
}

// The paper's Table 1 texts.
const char* const kPaperTexts[] = {"gē", "nē", "lē", "rī", "dē", "qī", "zī", "zhī", "hē", "xī", "cī", "chī", "sī", "shī"};

TEST(Synthesize, DefaultSpeakerHasATargetForEveryPhoneme) {
  for (const text::Phoneme& p : text::phoneme_inventory()) EXPECT_TRUE(speaker().targets.contains(p.id)) << p.id;
}

TEST(Synthesize, PaperTextsSynthesizeUnderBothModels) {
  for (Model model : {Model::paper, Model::cm}) {
    for (const char* text : kPaperTexts) {
      auto traj = synthesize(timeline_of(text), speaker(), {model, 100.0, {}});
      ASSERT_TRUE(traj.has_value()) << text << ": " << traj.error().message;
      EXPECT_GT(traj->frame_count(), 30u) << text;
    }
  }
}

// Eq. 1 per sensor: a sensor's amplitudes come from its own displacements. With targets that move one sensor
// only, that sensor's trajectory is the same in both scopes (its norms are the phonemes' norms); with two
// sensors moving in different proportions, the scopes differ.
TEST(Synthesize, Eq1PerSensorTakesEachSensorsAmplitudesFromItsOwnDisplacement) {
  Speaker s;
  const int tip = static_cast<int>(Sensor::tongue_tip);
  const int lip = static_cast<int>(Sensor::lower_lip);
  s.targets["a"].displacement_mm(tip, 2) = 8.0;
  s.targets["b"].displacement_mm(tip, 2) = 2.0;
  Timeline t;
  t.phonemes = {{"a", 0.1, 0.3, 0.2, 0}, {"b", 0.3, 0.5, 0.4, 1}, {"a", 0.5, 0.7, 0.6, 2}};
  t.duration_s = 0.8;
  CoarticulationParams per_sensor;
  per_sensor.eq1_scope = Eq1Scope::sensor;
  auto one = synthesize(t, s, {Model::paper, 100.0, {}});
  auto each = synthesize(t, s, {Model::paper, 100.0, per_sensor});
  ASSERT_TRUE(one && each);
  for (std::size_t f = 0; f < one->frame_count(); ++f)
    EXPECT_NEAR(one->displacement_mm[f](tip, 2), each->displacement_mm[f](tip, 2), 1e-12);
  s.targets["b"].displacement_mm(lip, 2) = -6.0;  // b now moves the lip most, the tip least
  auto one_lip = synthesize(t, s, {Model::paper, 100.0, {}});
  auto each_lip = synthesize(t, s, {Model::paper, 100.0, per_sensor});
  ASSERT_TRUE(one_lip && each_lip);
  double differ = 0;
  for (std::size_t f = 0; f < one_lip->frame_count(); ++f)
    differ = std::max(differ, std::abs(one_lip->displacement_mm[f](tip, 2) - each_lip->displacement_mm[f](tip, 2)));
  EXPECT_GT(differ, 0.1) << "b's tip amplitude is 0.75 per sensor, 0.21 per phoneme";
}

TEST(Synthesize, NewTextKeysEachSegmentAtItsPhonemesKeyFraction) {
  Speaker s = speaker();
  s.targets.at("zh").key_fraction = 0.25;
  Timeline t = timeline_of("zhī");
  place_key_times(t, s);
  ASSERT_EQ(t.phonemes.size(), 2u);
  EXPECT_NEAR(t.phonemes[0].key_s, t.phonemes[0].start_s + 0.25 * (t.phonemes[0].end_s - t.phonemes[0].start_s), 1e-12);
  EXPECT_NEAR(t.phonemes[1].key_s, 0.5 * (t.phonemes[1].start_s + t.phonemes[1].end_s), 1e-12) << "the default speaker's midpoint";
}

// Largest frame-to-frame change of any coordinate, mm.
double max_step(const Trajectories& traj) {
  double step = 0;
  for (std::size_t i = 1; i < traj.frame_count(); ++i)
    step = std::max(step, (traj.displacement_mm[i] - traj.displacement_mm[i - 1]).cwiseAbs().maxCoeff());
  return step;
}

TEST(Synthesize, TrajectoriesAreFiniteAndContinuous) {
  // Continuous: sampling four times as finely makes the largest step about four times smaller (a jump
  // would keep it the same). Tolerance: the ratio stays below 0.3 (0.25 for a smooth curve).
  const Timeline t = timeline_of("zhī chī shī rī bā pó mǎ fù");
  for (Model model : {Model::paper, Model::cm}) {
    auto coarse = synthesize(t, speaker(), {model, 250.0, {}});
    auto fine = synthesize(t, speaker(), {model, 1000.0, {}});
    ASSERT_TRUE(coarse.has_value() && fine.has_value());
    for (const Pose& p : fine->displacement_mm) ASSERT_TRUE(p.allFinite());
    EXPECT_LT(max_step(*fine) / max_step(*coarse), 0.3) << to_string(model);
    EXPECT_GT(max_step(*coarse), 0.0) << "something moves";
  }
}

TEST(Synthesize, IsolatedPhonemeUnderCmReachesItsTargetAtItsKeyTime) {
  for (const text::Phoneme& p : text::phoneme_inventory()) {
    Timeline t;
    t.phonemes.push_back({std::string(p.id), 0.3, 0.6, 0.45, 0});
    t.duration_s = 0.9;
    auto traj = synthesize(t, speaker(), {Model::cm, 100.0, {}});
    ASSERT_TRUE(traj.has_value());
    const Pose& at_key = traj->displacement_mm[45];
    const Pose& target = speaker().targets.at(std::string(p.id)).displacement_mm;
    // The silences' dominance never quite vanishes and a non-critical sensor's is weak (0.35), so the
    // blend reaches the target to within 1.5 % of the phoneme's largest displacement (measured: at most
    // 1.3 %, 0.08 mm for er), and starts from rest to within 3 % (measured 2.4 %).
    const double largest = target.cwiseAbs().maxCoeff();
    EXPECT_LE((at_key - target).cwiseAbs().maxCoeff(), 0.015 * largest) << p.id;
    EXPECT_LE(traj->displacement_mm[0].cwiseAbs().maxCoeff(), 0.03 * largest) << p.id << " starts at rest";
  }
}

TEST(Synthesize, CmBlendIsNormalized) {
  // One phoneme spanning the whole clip: eq. 4 normalized gives exactly its target at every frame.
  Timeline t;
  t.phonemes.push_back({"u", 0.0, 0.5, 0.25, 0});
  t.duration_s = 0.5;
  auto traj = synthesize(t, speaker(), {Model::cm, 100.0, {}});
  ASSERT_TRUE(traj.has_value());
  for (const Pose& p : traj->displacement_mm) EXPECT_LT((p - speaker().targets.at("u").displacement_mm).cwiseAbs().maxCoeff(), 1e-9);
}

// Eq. 4 evaluated by hand from eqs. 2–3 for two phonemes between two silences, at a few times.
TEST(Synthesize, TwoPhonemeBlendsMatchTheEquationsEvaluatedByHand) {
  Timeline t;
  t.phonemes.push_back({"b", 0.2, 0.3, 0.25, 0});
  t.phonemes.push_back({"a", 0.3, 0.6, 0.45, 0});
  t.duration_s = 0.8;
  const CoarticulationParams params;
  const PhonemeTarget& b = speaker().targets.at("b");
  const PhonemeTarget& a = speaker().targets.at("a");
  const auto tip = static_cast<int>(Sensor::tongue_tip);
  const auto lip = static_cast<int>(Sensor::lower_lip);
  auto cm = synthesize(t, speaker(), {Model::cm, 100.0, params});
  auto paper = synthesize(t, speaker(), {Model::paper, 100.0, params});
  ASSERT_TRUE(cm.has_value() && paper.has_value());
  const std::vector<double> alpha =
      paper_amplitudes(std::vector<double>{eq1_norm(b.displacement_mm, NormAxes::xz), eq1_norm(a.displacement_mm, NormAxes::xz)});
  for (std::size_t frame : {22u, 30u, 38u, 52u}) {
    const double time = static_cast<double>(frame) / 100.0;
    for (int s : {tip, lip}) {
      const double db = dominance_at(make_dominance(b.dominance(s), 0.2, 0.25, 0.3, params), time);
      const double da = dominance_at(make_dominance(a.dominance(s), 0.3, 0.45, 0.6, params), time);
      const double d_lead = dominance_at(make_dominance(1.0, 0.0, 0.1, 0.2, params), time);
      const double d_tail = dominance_at(make_dominance(1.0, 0.6, 0.7, 0.8, params), time);
      const double expected_z = (b.displacement_mm(s, 2) * db + a.displacement_mm(s, 2) * da) / (db + da + d_lead + d_tail);
      EXPECT_NEAR(cm->displacement_mm[frame](s, 2), expected_z, 1e-6) << "cm frame " << frame << " sensor " << s;
      const double pb = dominance_at(make_dominance(alpha[0], 0.2, 0.25, 0.3, params), time);
      const double pa = dominance_at(make_dominance(alpha[1], 0.3, 0.45, 0.6, params), time);
      EXPECT_NEAR(paper->displacement_mm[frame](s, 2), b.displacement_mm(s, 2) * pb + a.displacement_mm(s, 2) * pa, 1e-6)
          << "paper frame " << frame << " sensor " << s;
    }
  }
}

TEST(Synthesize, EqOneTakesItsNormOverXAndZUnlessAskedForXyz) {
  Pose lateral = Pose::Zero();
  lateral(0, 1) = 3.0;
  lateral(1, 0) = 4.0;
  EXPECT_DOUBLE_EQ(eq1_norm(lateral, NormAxes::xz), 4.0);
  EXPECT_DOUBLE_EQ(eq1_norm(lateral, NormAxes::xyz), 5.0);
  EXPECT_EQ(parse_norm_axes("xz"), NormAxes::xz);
  EXPECT_EQ(parse_norm_axes("xyz"), NormAxes::xyz);
  EXPECT_FALSE(parse_norm_axes("xy").has_value());

  // A speaker whose b moves the lip corners 30 mm sideways: with xyz b has the largest |R| (amplitude 1, a's
  // shrinks), with xz a has (the lateral move does not count), so a's key frame moves the tongue differently.
  Speaker wide = speaker();
  wide.targets.at("b").displacement_mm(static_cast<int>(Sensor::left_lip_corner), 1) = 30.0;
  Timeline t;
  t.phonemes.push_back({"b", 0.2, 0.3, 0.25, 0});
  t.phonemes.push_back({"a", 0.3, 0.6, 0.45, 0});
  t.duration_s = 0.8;
  CoarticulationParams xz, xyz;
  xyz.eq1_axes = NormAxes::xyz;
  auto by_xz = synthesize(t, wide, {Model::paper, 100.0, xz});
  auto by_xyz = synthesize(t, wide, {Model::paper, 100.0, xyz});
  auto plain = synthesize(t, speaker(), {Model::paper, 100.0, xz});
  ASSERT_TRUE(by_xz && by_xyz && plain);
  const auto tip = static_cast<int>(Sensor::tongue_tip);
  EXPECT_NEAR(by_xz->displacement_mm[45](tip, 2), plain->displacement_mm[45](tip, 2), 1e-9) << "xz ignores the lateral move";
  EXPECT_GT(std::abs(by_xyz->displacement_mm[45](tip, 2) - by_xz->displacement_mm[45](tip, 2)), 0.1);
}

TEST(Synthesize, PaperModelReachesTheLargestTargetAtItsKeyTime) {
  Timeline t;
  t.phonemes.push_back({"a", 0.3, 0.6, 0.45, 0});
  t.duration_s = 0.9;
  auto traj = synthesize(t, speaker(), {Model::paper, 100.0, {}});
  ASSERT_TRUE(traj.has_value());
  EXPECT_LT((traj->displacement_mm[45] - speaker().targets.at("a").displacement_mm).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Synthesize, BilabialKeepsTheLipsWhileTheTongueAnticipatesTheVowel) {
  const auto body_z = static_cast<int>(Sensor::tongue_body);
  const auto lower_lip_z = static_cast<int>(Sensor::lower_lip);
  auto at_b_key = [](std::string_view text) {
    const Timeline t = timeline_of(text);
    auto traj = synthesize(t, speaker(), {Model::cm, 1000.0, {}});
    EXPECT_TRUE(traj.has_value());
    return traj->displacement_mm[static_cast<std::size_t>(t.phonemes[0].key_s * 1000.0 + 0.5)];
  };
  const Pose bi = at_b_key("bi1");
  const Pose ba = at_b_key("ba1");
  // Tongue body: high for i, low for a (targets.tsv: +9.2 and -2.6 mm); during b it must already differ by more
  // than a fifth of that.
  const double vowels_apart = speaker().targets.at("i").displacement_mm(body_z, 2) - speaker().targets.at("a").displacement_mm(body_z, 2);
  ASSERT_GT(vowels_apart, 5.0);
  EXPECT_GT(bi(body_z, 2) - ba(body_z, 2), 0.2 * vowels_apart);
  // Lower lip: b's closure (+2 mm) dominates both; the vowels differ by 9 mm but b keeps them within 2.5 mm.
  EXPECT_LT(std::abs(bi(lower_lip_z, 2) - ba(lower_lip_z, 2)), 2.5);
}

TEST(Synthesize, ZhiRaisesAndRetractsTheTongueTipThenSpreadsTheLips) {
  const Timeline t = timeline_of("zhī");
  auto traj = synthesize(t, speaker(), {Model::cm, 1000.0, {}});
  ASSERT_TRUE(traj.has_value());
  const auto tip = static_cast<int>(Sensor::tongue_tip);
  const auto corner = static_cast<int>(Sensor::left_lip_corner);
  const Pose zh = traj->displacement_mm[static_cast<std::size_t>(t.phonemes[0].key_s * 1000.0 + 0.5)];
  const Pose i = traj->displacement_mm[static_cast<std::size_t>(t.phonemes[1].key_s * 1000.0 + 0.5)];
  EXPECT_GT(zh(tip, 2), 4.0);              // raised
  EXPECT_LT(zh(tip, 0), 0.0);              // retracted
  EXPECT_LT(i(corner, 0), zh(corner, 0));  // corners draw back from zh's protrusion for the vowel
  EXPECT_LT(i(corner, 0), -1.0);           // and spread: more than 1 mm back from rest
  EXPECT_GT(i(corner, 1), 0.8);            // and out (the left corner moves to +y)
}

TEST(Synthesize, UnknownPhonemeIsAnErrorNamingIt) {
  Timeline t;
  t.phonemes.push_back({"xx", 0.1, 0.2, 0.15, 0});
  t.duration_s = 0.3;
  auto traj = synthesize(t, speaker(), {});
  ASSERT_FALSE(traj.has_value());
  EXPECT_NE(traj.error().message.find("'xx'"), std::string::npos);
}

TEST(Synthesize, RejectsBadFpsAndDisorderedTimeline) {
  Timeline t;
  t.phonemes.push_back({"a", 0.1, 0.2, 0.15, 0});
  t.duration_s = 0.3;
  EXPECT_FALSE(synthesize(t, speaker(), {Model::cm, 0.0, {}}).has_value());
  EXPECT_FALSE(synthesize(t, speaker(), {Model::cm, 5000.0, {}}).has_value());
  t.phonemes.push_back({"i", 0.15, 0.25, 0.2, 0});  // overlaps the first
  EXPECT_FALSE(synthesize(t, speaker(), {}).has_value());
}

TEST(Synthesize, FrameCountCoversTheClipInclusive) {
  Timeline t;
  t.phonemes.push_back({"a", 0.1, 0.2, 0.15, 0});
  t.duration_s = 0.5;
  auto traj = synthesize(t, speaker(), {Model::cm, 60.0, {}});
  ASSERT_TRUE(traj.has_value());
  EXPECT_EQ(traj->frame_count(), 31u);
  EXPECT_DOUBLE_EQ(traj->time_s.back(), 0.5);
}

}  // namespace
}  // namespace fayin::synth
