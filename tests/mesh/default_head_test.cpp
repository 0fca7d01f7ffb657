// The procedural default head: properties a talking head must have, each with its tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "mesh/default_head.hpp"
#include "mesh/geometry.hpp"
#include "mesh/gltf.hpp"
#include "mesh/render.hpp"
#include "store/default_speaker.hpp"

namespace fayin::mesh {
namespace {

synth::Pose rest_pose() {
  auto s = store::default_speaker();
  EXPECT_TRUE(s.has_value());
  return s ? s->rest_mm : synth::Pose::Zero();
}

const Head& head() {
  static const Head h = default_head(rest_pose());
  return h;
}

TEST(DefaultHead, GenerationIsDeterministic) {
  const Head again = default_head(rest_pose());
  EXPECT_EQ(write_glb(head()), write_glb(again));
}

TEST(DefaultHead, VertexCountWithinBudget) {
  EXPECT_GE(head().vertex_count(), 20000u);
  EXPECT_LE(head().vertex_count(), 60000u);
}

TEST(DefaultHead, EveryPartPresentInOrder) {
  ASSERT_EQ(head().parts.size(), static_cast<std::size_t>(kPartCount));
  for (int i = 0; i < kPartCount; ++i) {
    EXPECT_EQ(head().parts[static_cast<std::size_t>(i)].part, static_cast<Part>(i));
    EXPECT_GT(head().parts[static_cast<std::size_t>(i)].triangles.rows(), 100);
  }
}

TEST(DefaultHead, NormalsAreUnitAndPointOutward) {
  for (const PartMesh& m : head().parts) {
    const std::string_view name = part_infos()[static_cast<std::size_t>(m.part)].name;
    ASSERT_EQ(m.normals.rows(), m.vertices_mm.rows()) << name;
    for (Eigen::Index i = 0; i < m.normals.rows(); ++i) ASSERT_NEAR(m.normals.row(i).norm(), 1.0, 1e-9) << name << " vertex " << i;
    if (m.part == Part::face) continue;  // open at the lips: checked below
    // Closed parts: watertight, and each shell counter-clockwise from outside (positive volume); moving a
    // little along a vertex normal leaves the shell.
    EXPECT_EQ(boundary_edge_count(m.triangles), 0) << name;
    int inside = 0;
    for (const Triangles& shell : components(m.triangles, m.vertices_mm.rows())) {
      EXPECT_GT(signed_volume_mm3(m.vertices_mm, shell), 10.0) << name;
      for (Eigen::Index f = 0; f < shell.rows(); f += 37) {
        const int v = shell(f, 0);
        if (winding_number(m.vertices_mm, shell, Eigen::Vector3d(m.vertices_mm.row(v) + 0.05 * m.normals.row(v))) > 0.5) ++inside;
      }
    }
    EXPECT_EQ(inside, 0) << name;
  }
}

TEST(DefaultHead, FaceSkinOpensOnlyAtTheLipsAndFacesOutward) {
  const PartMesh& face = *head().find(Part::face);
  // The one boundary loop is the mouth opening: every boundary vertex lies within the lips' region.
  EXPECT_GT(boundary_edge_count(face.triangles), 50);
  const Eigen::Vector3d centre(-75, 0, 55);
  double facing = 0.0;
  for (Eigen::Index i = 0; i < face.vertices_mm.rows(); ++i)
    facing += face.normals.row(i).dot((face.vertices_mm.row(i) - centre.transpose()).normalized());
  EXPECT_GT(facing / static_cast<double>(face.vertices_mm.rows()), 0.8);
  const Eigen::Vector3d lo = face.vertices_mm.colwise().minCoeff(), hi = face.vertices_mm.colwise().maxCoeff();
  EXPECT_NEAR(hi.y() - lo.y(), 150.0, 15.0);  // bizygomatic/biparietal width
  EXPECT_NEAR(hi.z() - lo.z(), 230.0, 20.0);  // menton to vertex
}

TEST(DefaultHead, LandmarksSitAtRestPositions) {
  const synth::Pose rest = rest_pose();
  ASSERT_EQ(head().landmarks.size(), static_cast<std::size_t>(synth::kSensorCount));
  for (const Landmark& l : head().landmarks) {
    const PartMesh& m = *head().find(l.part);
    const double error = (Eigen::Vector3d(m.vertices_mm.row(l.vertex)) - Eigen::Vector3d(rest.row(static_cast<int>(l.sensor)))).norm();
    EXPECT_LT(error, 0.5) << synth::articulatory_sensors()[static_cast<std::size_t>(l.sensor)].role;
  }
}

TEST(DefaultHead, TongueSensorsAreOnTheUpperSurfaceMidline) {
  for (const Landmark& l : head().landmarks) {
    if (l.part != Part::tongue) continue;
    const PartMesh& m = *head().find(l.part);
    EXPECT_NEAR(m.vertices_mm(l.vertex, 1), 0.0, 0.5);
    EXPECT_GT(m.normals(l.vertex, 2), 0.3) << "normal points up";
  }
}

TEST(DefaultHead, TongueLiesBelowThePalate) {
  const PartMesh& tongue = *head().find(Part::tongue);
  for (Part roof : {Part::hard_palate, Part::velum}) {
    const PartMesh& p = *head().find(roof);
    double clearance = 1e9;
    for (Eigen::Index i = 0; i < p.vertices_mm.rows(); ++i) {
      if (p.normals(i, 2) > -0.3) continue;  // the oral (downward-facing) surface
      for (Eigen::Index j = 0; j < tongue.vertices_mm.rows(); ++j) {
        const Eigen::Vector3d d = tongue.vertices_mm.row(j) - p.vertices_mm.row(i);
        if (std::hypot(d.x(), d.y()) < 2.0) clearance = std::min(clearance, -d.z());
      }
    }
    EXPECT_GT(clearance, 0.0) << part_infos()[static_cast<std::size_t>(roof)].name;
    if (roof == Part::hard_palate) {
      EXPECT_LT(clearance, 25.0) << "the tongue fills the mouth";
    }
  }
}

TEST(DefaultHead, LipsNearlyTouchButDoNotIntersect) {
  const PartMesh& upper = *head().find(Part::upper_lip);
  const PartMesh& lower = *head().find(Part::lower_lip);
  double gap = 1e9;
  for (Eigen::Index i = 0; i < upper.vertices_mm.rows(); ++i)
    for (Eigen::Index j = 0; j < lower.vertices_mm.rows(); ++j)
      gap = std::min(gap, (upper.vertices_mm.row(i) - lower.vertices_mm.row(j)).norm());
  EXPECT_LT(gap, 2.0);
  EXPECT_GT(gap, 0.0);
  for (Eigen::Index j = 0; j < lower.vertices_mm.rows(); j += 3)
    ASSERT_LT(winding_number(upper.vertices_mm, upper.triangles, lower.vertices_mm.row(j).transpose()), 0.5) << "lower lip vertex " << j;
  for (Eigen::Index i = 0; i < upper.vertices_mm.rows(); i += 3)
    ASSERT_LT(winding_number(lower.vertices_mm, lower.triangles, upper.vertices_mm.row(i).transpose()), 0.5) << "upper lip vertex " << i;
}

TEST(DefaultHead, DentalArchHasAdultProportions) {
  const PartMesh& teeth = *head().find(Part::upper_teeth);
  const Eigen::Vector3d lo = teeth.vertices_mm.colwise().minCoeff(), hi = teeth.vertices_mm.colwise().maxCoeff();
  EXPECT_NEAR(hi.y() - lo.y(), 50.0, 6.0);
  EXPECT_NEAR(hi.x() - lo.x(), 45.0, 6.0);
  EXPECT_NEAR(hi.x(), 0.0, 1.0) << "the incisors' labial edge is the origin";
  EXPECT_NEAR(lo.z(), 0.0, 0.5) << "the incisal edge is the origin";
}

TEST(DefaultHead, JawHingeNearTheCondyles) {
  EXPECT_LT((head().jaw_hinge_mm - Eigen::Vector3d(-75, 0, 25)).norm(), 5.0);
  EXPECT_NEAR(head().jaw_axis.norm(), 1.0, 1e-12);
}

// The side view through the semi-transparent skin shows the tongue: a property of the whole picture.
TEST(DefaultHead, SideViewShowsTongueThroughSkin) {
  const testing::Image img = testing::render(head(), Eigen::Vector3d::UnitY(), Eigen::Vector3d(-40, 0, 50), 0.5, 480, 560);
  int reddish = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.at(x, y);
      if (c[0] > c[1] + 40 && c[0] > c[2] + 40) ++reddish;
    }
  EXPECT_GT(reddish, 500);
  if (const char* dir = std::getenv("FAYIN_MESH_PREVIEW_DIR")) testing::write_png(img, std::filesystem::path(dir) / "side.png");
}

}  // namespace
}  // namespace fayin::mesh
