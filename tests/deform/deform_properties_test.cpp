// DFFD properties on every test head (tolerances stated per check): zero displacement is the identity
// (exactly), landmarks follow their sensors (1e-9 mm), weights are partitions of unity (1e-9) and
// non-negative, translating all controls translates the part (1e-9 mm), parts a sensor does not drive do
// not move (exactly), and nothing is ever NaN.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "deform/dffd.hpp"
#include "deform/head_fixture.hpp"
#include "deform/head_frame.hpp"

namespace fayin::deform {
namespace {

using mesh::Part;
using synth::Sensor;
using testing::bound_heads;

synth::Pose random_pose(unsigned seed, double amplitude_mm) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude_mm, amplitude_mm);
  synth::Pose p;
  for (int i = 0; i < p.size(); ++i) p.data()[i] = u(rng);
  return p;
}

TEST(DeformProperties, ZeroDisplacementLeavesEveryVertexExactlyWhereItWas) {
  for (const auto& h : bound_heads()) {
    HeadFrame frame;
    deform_head(h.head, h.binding, FrameInput{}, frame);
    for (std::size_t i = 0; i < h.head.parts.size(); ++i)
      EXPECT_TRUE(frame.parts[i] == h.head.parts[i].vertices_mm) << h.name << " " << part_name(h.head.parts[i].part);
    EXPECT_EQ(frame.clamped_vertices, 0u) << h.name;
  }
}

TEST(DeformProperties, WeightsOfEveryVertexSumToOneAndAreNonNegative) {
  for (const auto& h : bound_heads())
    for (const PartBinding& pb : h.binding.parts) {
      if (pb.motion != Motion::dffd) continue;
      const Weights& w = pb.weights.weights;
      ASSERT_EQ(w.rows(), h.head.find(pb.part)->vertices_mm.rows());
      double worst = 0, most_negative = 0;
      for (int r = 0; r < w.rows(); ++r) {
        double sum = 0;
        for (Weights::InnerIterator it(w, r); it; ++it) {
          sum += it.value();
          most_negative = std::min(most_negative, it.value());
        }
        worst = std::max(worst, std::abs(sum - 1.0));
      }
      EXPECT_LE(worst, 1e-9) << h.name << " " << part_name(pb.part);
      EXPECT_GE(most_negative, 0.0) << h.name << " " << part_name(pb.part);
    }
}

TEST(DeformProperties, EachLandmarkFollowsItsSensorExactly) {
  const synth::Pose d = random_pose(7, 6.0);
  for (const auto& h : bound_heads())
    for (const mesh::Landmark& l : h.head.landmarks) {
      const auto index = static_cast<std::size_t>(
          std::find_if(h.head.parts.begin(), h.head.parts.end(), [&](const auto& p) { return p.part == l.part; }) - h.head.parts.begin());
      const PartBinding& pb = h.binding.parts[index];
      ASSERT_EQ(pb.motion, Motion::dffd);
      Points dp, out;
      control_displacements(pb.controls, d, axis_rotation(h.binding.jaw.axis, 0.3), h.binding.jaw.hinge_mm, dp);
      apply_dffd(pb.weights.weights, h.head.parts[index].vertices_mm, dp, out);
      const Eigen::RowVector3d expected = h.head.parts[index].vertices_mm.row(l.vertex) + d.row(static_cast<int>(l.sensor));
      EXPECT_LE((out.row(l.vertex) - expected).cwiseAbs().maxCoeff(), 1e-9)
          << h.name << " " << synth::articulatory_sensors()[static_cast<std::size_t>(l.sensor)].role;
    }
}

TEST(DeformProperties, TheDriveMatrixGivesTheSameFramesAsTheFullWeights) {
  // A frame multiplies only the moving columns and rows of W (dffd.hpp); it must equal X0 + W·ΔP exactly.
  const synth::Pose d = random_pose(5, 4.0);
  for (const auto& h : bound_heads())
    for (std::size_t i = 0; i < h.head.parts.size(); ++i) {
      const PartBinding& pb = h.binding.parts[i];
      if (pb.motion != Motion::dffd) continue;
      Points dp, full;
      control_displacements(pb.controls, d, axis_rotation(h.binding.jaw.axis, -0.05), h.binding.jaw.hinge_mm, dp);
      apply_dffd(pb.weights.weights, h.head.parts[i].vertices_mm, dp, full);
      Points driven = h.head.parts[i].vertices_mm;
      apply_drive(pb.drive, h.head.parts[i].vertices_mm, dp, driven);
      EXPECT_TRUE(driven == full) << h.name << " " << part_name(pb.part);
      // The mouth ring keeps the face still away from the mouth: most face vertices never move.
      if (pb.part == Part::face) { EXPECT_LT(pb.drive.rows.size(), static_cast<std::size_t>(full.rows()) / 2) << h.name; }
    }
}

TEST(DeformProperties, TranslatingAllControlPointsTranslatesThePart) {
  const Eigen::RowVector3d t(3.5, -2.25, 7.0);
  for (const auto& h : bound_heads())
    for (std::size_t i = 0; i < h.head.parts.size(); ++i) {
      const PartBinding& pb = h.binding.parts[i];
      if (pb.motion != Motion::dffd) continue;
      const Points dp = t.replicate(pb.controls.rest_mm.rows(), 1);
      Points out;
      apply_dffd(pb.weights.weights, h.head.parts[i].vertices_mm, dp, out);
      const Points expected = h.head.parts[i].vertices_mm.rowwise() + t;
      EXPECT_LE((out - expected).cwiseAbs().maxCoeff(), 1e-9) << h.name << " " << part_name(pb.part);
    }
}

// The parts each sensor may move: the DFFD parts it drives, and for the lower lip also the jaw it derives
// and everything riding on the jaw.
std::set<Part> driven_by(Sensor s) {
  std::set<Part> parts;
  for (int p = 0; p < mesh::kPartCount; ++p)
    for (Sensor d : driving_sensors(static_cast<Part>(p)))
      if (d == s) parts.insert(static_cast<Part>(p));
  // The lower lip turns the jaw, which carries the lower teeth and gum, the lower lip's anchors, the chin and the
  // tongue's floor anchors.
  if (s == Sensor::lower_lip) parts.insert({Part::jaw, Part::lower_teeth, Part::lower_gum, Part::lower_lip, Part::face, Part::tongue});
  return parts;
}

TEST(DeformProperties, PartsASensorDoesNotDriveDoNotMove) {
  for (const auto& h : bound_heads())
    for (int s = 0; s < synth::kSensorCount; ++s) {
      FrameInput input;
      input.displacement_mm.row(s) << -1.5, 1.0, -2.0;  // down and back: clear of the roof
      HeadFrame frame;
      deform_head(h.head, h.binding, input, frame);
      const std::set<Part> driven = driven_by(static_cast<Sensor>(s));
      for (std::size_t i = 0; i < h.head.parts.size(); ++i) {
        const Part p = h.head.parts[i].part;
        const double moved = (frame.parts[i] - h.head.parts[i].vertices_mm).cwiseAbs().maxCoeff();
        const auto role = synth::articulatory_sensors()[static_cast<std::size_t>(s)].role;
        if (driven.contains(p))
          EXPECT_GT(moved, 0.01) << h.name << ": " << role << " should move " << part_name(p);  // 1.8 mm input
        else
          EXPECT_EQ(moved, 0.0) << h.name << ": " << role << " moved " << part_name(p);
      }
    }
}

TEST(DeformProperties, FramesAreFiniteAndFailedCoordinatesAreCounted) {
  for (const auto& h : bound_heads()) {
    std::size_t vertices = 0, counted = 0;
    for (const PartBinding& pb : h.binding.parts) {
      if (pb.motion != Motion::dffd) continue;
      vertices += static_cast<std::size_t>(pb.weights.weights.rows());
      counted += pb.weights.sibson_count + pb.weights.barycentric_count + pb.weights.nearest_count;
      std::cout << "[ info ] " << h.name << " " << part_name(pb.part) << ": " << pb.weights.weights.rows() << " vertices, "
                << pb.controls.rest_mm.rows() << " controls, sibson " << pb.weights.sibson_count << ", barycentric "
                << pb.weights.barycentric_count << ", nearest " << pb.weights.nearest_count << "\n";
    }
    EXPECT_EQ(counted, vertices) << h.name;
    HeadFrame frame;
    deform_head(h.head, h.binding, FrameInput{random_pose(11, 8.0), 0.7}, frame);
    for (const Points& p : frame.parts) EXPECT_TRUE(p.allFinite()) << h.name;
  }
}

}  // namespace
}  // namespace fayin::deform
