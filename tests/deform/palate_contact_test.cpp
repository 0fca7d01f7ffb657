// The electropalatograph's electrodes on the default head's roof, the contacts they report at rest and at the
// key frames of zi and zhi, n and l, the tongue sides' bracing and the tongue apex's rule
// (deform/palate_contact.hpp, tongue_sides.hpp, control_layout.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "deform/head_fixture.hpp"
#include "deform/head_frame.hpp"
#include "deform/surface_field.hpp"
#include "deform/tongue_sides.hpp"
#include "pipeline/utterance.hpp"

namespace fayin::deform {
namespace {

const testing::BoundHead& default_bound_head() {
  for (const auto& h : testing::bound_heads())
    if (h.name == "default") return h;
  ADD_FAILURE() << "no default head";
  return testing::bound_heads().front();
}

std::optional<pipeline::Utterance> utterance(const char* text) {
  pipeline::UtteranceRequest request;
  request.text = text;
  request.timing = pipeline::TimingSource::table;
  request.synthesis.fps = 100.0;
  auto u = pipeline::synthesize_utterance(request, testing::test_speaker());
  EXPECT_TRUE(u) << text;
  if (!u) return std::nullopt;
  return std::move(*u);
}

// The input of the frame at the first phoneme's key time (table timing: deterministic).
FrameInput first_key_input(const char* text) {
  const auto u = utterance(text);
  if (!u) return {};
  const double key = u->timeline.phonemes.front().key_s;
  std::size_t f = 0;
  while (f + 1 < u->trajectories.frame_count() && u->trajectories.time_s[f + 1] <= key) ++f;
  return frame_inputs(u->trajectories, u->timeline, JawFloor::vowels)[f];
}

HeadFrame first_key_frame(const testing::BoundHead& h, const char* text) {
  HeadFrame frame;
  deform_head(h.head, h.binding, first_key_input(text), frame);
  return frame;
}

// The electrodes on in the outer columns (each row's first and last), by side.
struct OuterContacts {
  int right = 0, left = 0;
};
OuterContacts outer_contacts(const EpgLayout& layout, std::uint64_t on) {
  OuterContacts c;
  for (std::size_t i = 0; i < layout.electrodes.size(); ++i) {
    if (!((on >> i) & 1)) continue;
    const Electrode& e = layout.electrodes[i];
    c.right += e.column == 0 ? 1 : 0;
    c.left += e.column == epg_row_size(e.row) - 1 ? 1 : 0;
  }
  return c;
}

std::size_t tongue_index(const testing::BoundHead& h) {
  for (std::size_t i = 0; i < h.head.parts.size(); ++i)
    if (h.head.parts[i].part == mesh::Part::tongue) return i;
  ADD_FAILURE() << "no tongue";
  return 0;
}

// The lowest and highest row with one of its two middle electrodes on (where the midline touches).
std::pair<int, int> middle_row_span(const EpgLayout& layout, std::uint64_t on) {
  int lo = kEpgRows, hi = -1;
  for (std::size_t i = 0; i < layout.electrodes.size(); ++i) {
    const Electrode& e = layout.electrodes[i];
    const bool middle = e.column == epg_row_size(e.row) / 2 - 1 || e.column == epg_row_size(e.row) / 2;
    if (middle && ((on >> i) & 1)) lo = std::min(lo, e.row), hi = std::max(hi, e.row);
  }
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
  // Every electrode lies on the palate, inside the upper teeth: none on a tooth's crown.
  const mesh::PartMesh* teeth = h.head.find(mesh::Part::upper_teeth);
  ASSERT_NE(teeth, nullptr);
  const SurfaceField teeth_surface({teeth});
  for (const Electrode& e : layout.electrodes)
    EXPECT_TRUE(teeth_surface.span_at(e.position_mm.x(), e.position_mm.y()).empty())
        << "row " << e.row << " column " << e.column << " lies on a tooth at " << e.position_mm.transpose();
  // The front row 0.7 mm behind the central incisors' lingual face (7 mm back; the gum in front of the palate does
  // not pull it forward), on their lingual gum line; the back row at the palate's end.
  double incisors_lingual = 0.0;
  for (Eigen::Index k = 0; k < teeth->vertices_mm.rows(); ++k)
    if (std::abs(teeth->vertices_mm(k, 1)) < 3.0 && teeth->vertices_mm(k, 2) > 5.0)
      incisors_lingual = std::min(incisors_lingual, teeth->vertices_mm(k, 0));
  EXPECT_NEAR(layout.electrodes.front().position_mm.x(), incisors_lingual - 0.7, 1e-9);
  for (int column = 0; column < epg_row_size(0); ++column)
    EXPECT_NEAR(layout.electrodes[static_cast<std::size_t>(column)].position_mm.z(), 8.75, 1.25)
        << "column " << column << " of the front row: on the lingual gum line (JD3's 8 mm at the midline, the gum's margin "
        << "beside it)";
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
  // (post-alveolar): their midline contacts must lie in different rows, and the patterns (the braced sides'
  // too) differ in at least 6 electrodes.
  const auto& h = default_bound_head();
  const HeadFrame zi = first_key_frame(h, "zī");
  const HeadFrame zhi = first_key_frame(h, "zhī");
  ASSERT_NE(zi.palate_contacts, 0u) << "z touches the palate";
  ASSERT_NE(zhi.palate_contacts, 0u) << "zh touches the palate";
  const auto [zi_front, zi_back] = middle_row_span(h.binding.epg, zi.palate_contacts);
  const auto [zhi_front, zhi_back] = middle_row_span(h.binding.epg, zhi.palate_contacts);
  std::cout << "[ info ] midline contact rows: z " << zi_front << "-" << zi_back << " (" << contact_count(zi.palate_contacts) << " on), zh "
            << zhi_front << "-" << zhi_back << " (" << contact_count(zhi.palate_contacts) << " on)\n";
  EXPECT_LE(zi_back, 1) << "z's midline contacts are in the front two rows";
  EXPECT_GE(zhi_front, 2) << "zh's are behind them";
  EXPECT_GE(contact_count(zi.palate_contacts ^ zhi.palate_contacts), 6);
}

TEST(TongueSides, NSealsTheSidesAgainstThePalateAndLLowersThem) {
  // Both are apical alveolars; on a palate n shows the horseshoe (the sides sealed along the margins) and l
  // only the tip's contact, its sides lowered for the air (tongue_sides.hpp).
  const auto& h = default_bound_head();
  const HeadFrame n = first_key_frame(h, "nē");
  const HeadFrame l = first_key_frame(h, "lē");
  const OuterContacts n_outer = outer_contacts(h.binding.epg, n.palate_contacts);
  const OuterContacts l_outer = outer_contacts(h.binding.epg, l.palate_contacts);
  std::cout << "[ info ] outer electrodes on: n " << n_outer.right << " right, " << n_outer.left << " left; l " << l_outer.right << ", "
            << l_outer.left << "; " << contact_count(n.palate_contacts ^ l.palate_contacts) << " electrodes differ\n";
  EXPECT_GE(n_outer.right, 3);
  EXPECT_GE(n_outer.left, 3);
  EXPECT_EQ(l_outer.right + l_outer.left, 0);
  EXPECT_GE(contact_count(n.palate_contacts ^ l.palate_contacts), 6);
  EXPECT_GT(n.braced_vertices, 0u);
}

// The rows in which every electrode is on: a closure across the palate.
std::vector<int> closed_rows(const EpgLayout& layout, std::uint64_t on) {
  std::vector<int> rows;
  for (int row = 0; row < kEpgRows; ++row) {
    bool all = true, any = false;
    for (std::size_t k = 0; k < layout.electrodes.size(); ++k)
      if (layout.electrodes[k].row == row) {
        any = true;
        all = all && ((on >> k) & 1u) != 0;
      }
    if (any && all) rows.push_back(row);
  }
  return rows;
}

TEST(TongueSides, AClosureSealsTheSidesUpToItAndAnApproximantOrFricativeDoesNot) {
  // ch (an affricate) stops the air at the post-alveolar roof, which takes the sides held on the roof up to its
  // closure: a row of the palate closed from edge to edge. r (an approximant) and sh (a fricative) at the same
  // place leave the middle open; l, its sides lowered, closes nothing. n's seal lights more of the front rows
  // than the same frame unsealed. s seals its sides too, and its groove keeps the middle open (below).
  EXPECT_EQ(seal_target("ch"), 1.0);
  EXPECT_EQ(seal_target("n"), 1.0);
  EXPECT_EQ(seal_target("q"), 1.0);
  EXPECT_EQ(seal_target("s"), 1.0);
  for (const char* open : {"r", "sh", "l", "x", "g", "b", "i", "a"}) EXPECT_EQ(seal_target(open), 0.0) << open;
  const auto& h = default_bound_head();
  EXPECT_GT(first_key_input("chī").tongue_seal, 0.5);
  EXPECT_FALSE(closed_rows(h.binding.epg, first_key_frame(h, "chī").palate_contacts).empty()) << "ch closes a row";
  for (const char* text : {"rī", "shī", "lē"}) {
    EXPECT_LT(first_key_input(text).tongue_seal, 0.5) << text;
    EXPECT_TRUE(closed_rows(h.binding.epg, first_key_frame(h, text).palate_contacts).empty()) << text << " closes no row";
  }
  EXPECT_GE(contact_count(first_key_frame(h, "rī").palate_contacts ^ first_key_frame(h, "chī").palate_contacts), 6);

  FrameInput n = first_key_input("nē");
  EXPECT_GT(n.tongue_seal, 0.5);
  HeadFrame sealed, unsealed;
  deform_head(h.head, h.binding, n, sealed);
  n.tongue_seal = 0.0;
  deform_head(h.head, h.binding, n, unsealed);
  const std::uint64_t front_rows = (std::uint64_t{1} << 30) - 1;  // rows 0-3: 6 + 3 · 8 electrodes
  std::cout << "[ info ] n's front four rows: " << contact_count(sealed.palate_contacts & front_rows) << " electrodes on sealed, "
            << contact_count(unsealed.palate_contacts & front_rows) << " unsealed\n";
  EXPECT_GE(contact_count(sealed.palate_contacts & front_rows), contact_count(unsealed.palate_contacts & front_rows) + 2);
}

// The midline's nearest approach to the roof: the least gap, over the tongue's vertices within 1 mm of the
// midline, between a vertex and the roof above it.
double midline_gap_mm(const testing::BoundHead& h, const HeadFrame& frame) {
  const Points& t = frame.parts[tongue_index(h)];
  double gap = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < t.rows(); ++i)
    if (std::abs(t(i, 1)) < 1.0) gap = std::min(gap, h.binding.roof.ceiling_at(t(i, 0), t(i, 1)) - t(i, 2));
  return gap;
}

TEST(TongueSides, ASibilantFricativeKeepsAGrooveDownTheMiddle) {
  // s, sh and x let the air through a channel down the middle: at their key frames no middle electrode is on
  // and the midline stays farther than EPG's contact distance from the roof, with the sides on it; z, the
  // affricate at s's place, closes the middle of the front row.
  for (const char* grooved : {"s", "sh", "x"}) EXPECT_EQ(groove_target(grooved), 1.0) << grooved;
  for (const char* plain : {"z", "c", "zh", "ch", "j", "q", "d", "n", "l", "r", "i", "a"}) EXPECT_EQ(groove_target(plain), 0.0) << plain;
  const auto& h = default_bound_head();
  EXPECT_GT(first_key_input("sī").tongue_groove, 0.5);
  EXPECT_LT(first_key_input("zī").tongue_groove, 0.5);
  const HeadFrame si = first_key_frame(h, "sī"), shi = first_key_frame(h, "shī"), zi = first_key_frame(h, "zī");
  std::cout << "[ info ] midline gap to the roof: s " << midline_gap_mm(h, si) << " mm, sh " << midline_gap_mm(h, shi) << " mm, z "
            << midline_gap_mm(h, zi) << " mm\n";
  for (const auto& [text, frame] : {std::pair{"sī", &si}, std::pair{"shī", &shi}}) {
    EXPECT_EQ(middle_row_span(h.binding.epg, frame->palate_contacts).second, -1) << text << ": no middle electrode on";
    EXPECT_GT(midline_gap_mm(h, *frame), kContactDistance_mm) << text;
    const OuterContacts sides = outer_contacts(h.binding.epg, frame->palate_contacts);
    EXPECT_GE(std::min(sides.right, sides.left), 2) << text << ": the sides are on the roof";
  }
  EXPECT_EQ(middle_row_span(h.binding.epg, zi.palate_contacts).first, 0) << "z closes the front row's middle";
  EXPECT_LE(midline_gap_mm(h, zi), kContactDistance_mm);
  // s's sides are sealed forward of sh's: s's first lateral contact is rows ahead of sh's.
  const auto first_row = [&](std::uint64_t on) {
    for (std::size_t i = 0; i < h.binding.epg.electrodes.size(); ++i)
      if ((on >> i) & 1) return h.binding.epg.electrodes[i].row;
    return kEpgRows;
  };
  EXPECT_LT(first_row(si.palate_contacts), first_row(shi.palate_contacts));
}

TEST(TongueSides, BracingFollowsTheTimeline) {
  EXPECT_EQ(brace_target("s"), 1.0);
  EXPECT_EQ(brace_target("n"), 1.0);
  EXPECT_EQ(brace_target("l"), -1.0);
  EXPECT_EQ(brace_target("a"), 0.0);
  EXPECT_GT(first_key_input("nē").tongue_bracing, 0.5);
  EXPECT_LT(first_key_input("lē").tongue_bracing, -0.5);
  const auto u = utterance("nē");
  ASSERT_TRUE(u);
  ASSERT_GT(u->timeline.phonemes.front().start_s, 0.0) << "the table's timing starts with silence";
  EXPECT_LT(std::abs(tongue_bracing(u->timeline, 0.0)), 0.25) << "the tongue is relaxed before speech";
}

TEST(TongueSides, NoBracingLeavesTheTongueBitForBitAndTheMidlineNeverMoves) {
  const auto& h = default_bound_head();
  const Points& rest = h.head.parts[tongue_index(h)].vertices_mm;
  const SideRig& rig = h.binding.tongue_sides;
  ASSERT_FALSE(rig.empty());
  for (const int i : rig.rows) EXPECT_NE(rest(i, 1), 0.0) << "vertex " << i << " is on the midline";
  Points x = rest;
  EXPECT_EQ(brace_sides(rig, 0.0, 1.0, x), 0u);
  EXPECT_EQ(x, rest);
  for (const double b : {1.0, -1.0}) {
    x = rest;
    EXPECT_GT(brace_sides(rig, b, b > 0 ? 1.0 : 0.0, x), 0u);
    std::size_t moved = 0;
    for (Eigen::Index i = 0; i < rest.rows(); ++i) {
      if (rest(i, 1) == 0.0) { EXPECT_EQ(x.row(i), rest.row(i)) << "midline vertex " << i << " at bracing " << b; }
      moved += x.row(i) != rest.row(i) ? 1 : 0;
    }
    EXPECT_GT(moved, 100u) << "bracing " << b;
  }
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
