// The electropalatograph's electrodes on the default head's roof, the contacts they report at rest and at the
// key frames of zi and zhi, and the tongue apex's rule (deform/palate_contact.hpp, control_layout.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "deform/head_fixture.hpp"
#include "deform/head_frame.hpp"
#include "pipeline/utterance.hpp"

namespace fayin::deform {
namespace {

const testing::BoundHead& default_bound_head() {
  for (const auto& h : testing::bound_heads())
    if (h.name == "default") return h;
  ADD_FAILURE() << "no default head";
  return testing::bound_heads().front();
}

// The frame at the first phoneme's key time (table timing: deterministic).
HeadFrame first_key_frame(const testing::BoundHead& h, const char* text) {
  pipeline::UtteranceRequest request;
  request.text = text;
  request.timing = pipeline::TimingSource::table;
  request.synthesis.fps = 100.0;
  auto u = pipeline::synthesize_utterance(request, testing::test_speaker());
  EXPECT_TRUE(u) << text;
  HeadFrame frame;
  if (!u) return frame;
  const double key = u->timeline.phonemes.front().key_s;
  std::size_t f = 0;
  while (f + 1 < u->trajectories.frame_count() && u->trajectories.time_s[f + 1] <= key) ++f;
  deform_head(h.head, h.binding, frame_inputs(u->trajectories, u->timeline)[f], frame);
  return frame;
}

// The lowest and highest row with an electrode on.
std::pair<int, int> row_span(const EpgLayout& layout, std::uint64_t on) {
  int lo = kEpgRows, hi = -1;
  for (std::size_t i = 0; i < layout.electrodes.size(); ++i)
    if ((on >> i) & 1) lo = std::min(lo, layout.electrodes[i].row), hi = std::max(hi, layout.electrodes[i].row);
  return {lo, hi};
}

TEST(PalateContact, SixtyTwoElectrodesInEightRowsFromTheIncisorsBackOnTheRoof) {
  const auto& h = default_bound_head();
  const EpgLayout& layout = h.binding.epg;
  ASSERT_EQ(layout.electrodes.size(), static_cast<std::size_t>(kEpgElectrodes));
  std::size_t i = 0;
  double previous_x = 1e9;
  for (int row = 0; row < kEpgRows; ++row) {
    ASSERT_EQ(epg_row_size(row), row == 0 ? 6 : 8);
    double previous_y = -1e9;
    for (int column = 0; column < epg_row_size(row); ++column, ++i) {
      const Electrode& e = layout.electrodes[i];
      EXPECT_EQ(e.row, row);
      EXPECT_EQ(e.column, column);
      EXPECT_GT(e.position_mm.y(), previous_y) << "row " << row << ": from the speaker's right to left";
      previous_y = e.position_mm.y();
      EXPECT_NEAR(e.position_mm.z(), h.binding.roof.ceiling_at(e.position_mm.x(), e.position_mm.y()), 1e-9) << "on the roof";
    }
    const double x = layout.electrodes[i - 1].position_mm.x();
    EXPECT_LT(x, previous_x) << "row " << row << " lies behind the one before";
    previous_x = x;
  }
  // The front row just behind the incisors (their lingual face is 7 mm back), the back row at the palate's end.
  EXPECT_GT(layout.electrodes.front().position_mm.x(), -10.0);
  EXPECT_LT(layout.electrodes.back().position_mm.x(), -40.0);
}

TEST(PalateContact, TheRestingTongueTouchesNothing) {
  const auto& h = default_bound_head();
  HeadFrame frame;
  deform_head(h.head, h.binding, FrameInput{}, frame);
  EXPECT_EQ(frame.palate_contacts, 0u);
}

TEST(PalateContact, ZTouchesTheFrontRowsAndZhFartherBack) {
  // z's apex presses behind the upper incisors (dental), zh's on the roof behind the alveolar ridge
  // (post-alveolar): their contacts must lie in different rows and differ in at least 4 electrodes.
  const auto& h = default_bound_head();
  const HeadFrame zi = first_key_frame(h, "zī");
  const HeadFrame zhi = first_key_frame(h, "zhī");
  ASSERT_NE(zi.palate_contacts, 0u) << "z touches the palate";
  ASSERT_NE(zhi.palate_contacts, 0u) << "zh touches the palate";
  const auto [zi_front, zi_back] = row_span(h.binding.epg, zi.palate_contacts);
  const auto [zhi_front, zhi_back] = row_span(h.binding.epg, zhi.palate_contacts);
  std::cout << "[ info ] contact rows: z " << zi_front << "-" << zi_back << " (" << contact_count(zi.palate_contacts) << " on), zh "
            << zhi_front << "-" << zhi_back << " (" << contact_count(zhi.palate_contacts) << " on)\n";
  EXPECT_LE(zi_back, 1) << "z's contacts are in the front two rows";
  EXPECT_GE(zhi_front, 2) << "zh's contacts are behind them";
  EXPECT_GE(contact_count(zi.palate_contacts ^ zhi.palate_contacts), 4);
}

TEST(TongueApex, FollowsTheTipAndTurnsUpTwiceAsFarAsTheBlade) {
  PartControls c;
  c.apex_from_tip_mm = Eigen::Vector3d(2.0, 0.0, -2.5);
  c.blade_rest_mm = Eigen::Vector3d(22.0, 0.0, 0.0);
  EXPECT_LT(tongue_apex_displacement(c, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).norm(), 1e-12) << "rest stays";
  const Eigen::Vector3d shift(1.0, 0.5, 3.0);
  EXPECT_LT((tongue_apex_displacement(c, shift, shift) - shift).norm(), 1e-12) << "a translation of the blade moves the apex with it";
  // Raise the tip by 22 mm against the body: the blade turns 45°, the apex offset 90° (kApexTurnGain 2).
  const Eigen::Vector3d tip(0.0, 0.0, 22.0);
  const Eigen::Vector3d moved = tongue_apex_displacement(c, tip, Eigen::Vector3d::Zero());
  const Eigen::Vector3d expected = tip + Eigen::Vector3d(2.5, 0.0, 2.0) - c.apex_from_tip_mm;  // (2, -2.5) turned 90°
  EXPECT_LT((moved - expected).norm(), 1e-9) << moved.transpose();
  // A blade tilted down (the body raised, as for j q x) does not turn the apex down: it moves with the tip only.
  const Eigen::Vector3d body_up(0.0, 0.0, 9.0);
  EXPECT_LT((tongue_apex_displacement(c, Eigen::Vector3d::Zero(), body_up)).norm(), 1e-12);
  // Turned far back, the apex stops at kApexMaxTurn_rad.
  const Eigen::Vector3d folded = tongue_apex_displacement(c, Eigen::Vector3d(-40.0, 0.0, 10.0), Eigen::Vector3d::Zero());
  const Eigen::Vector3d offset = folded + c.apex_from_tip_mm - Eigen::Vector3d(-40.0, 0.0, 10.0);
  const double turn = std::atan2(offset.z(), offset.x()) - std::atan2(-2.5, 2.0);
  EXPECT_NEAR(turn, kApexMaxTurn_rad, 1e-9);
}

TEST(TongueApex, TheDefaultHeadHasAnApexControlAheadOfTheTipSensor) {
  const auto& h = default_bound_head();
  for (const PartBinding& pb : h.binding.parts) {
    if (pb.part != mesh::Part::tongue) continue;
    int apexes = 0;
    for (Rig r : pb.controls.rig) apexes += r == Rig::apex;
    EXPECT_EQ(apexes, 1);
    EXPECT_GT(pb.controls.apex_from_tip_mm.x(), 0.0) << "the apex is ahead of the tip sensor";
  }
}

}  // namespace
}  // namespace fayin::deform
