// The procedural default head: properties a talking head must have, each with its tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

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

// Smooth enough to show the tongue's shape, small enough to stream: the parts whose vertices every frame carries
// (face, lips, tongue, velum; the jaw and lower teeth travel as one angle, docs/streaming.md) stay within the
// vertex budget that keeps a 60 fps delta frame near 8 KB.
TEST(DefaultHead, VertexCountWithinBudget) {
  EXPECT_GE(head().vertex_count(), 10000u);
  std::size_t streamed = 0;
  for (Part p : {Part::face, Part::upper_lip, Part::lower_lip, Part::tongue, Part::velum}) streamed += head().find(p)->vertices_mm.rows();
  EXPECT_LE(streamed, 13000u);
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
  // The one boundary loop is the mouth opening: every boundary vertex lies near the lips (the opening ring
  // is tucked 1 mm inside the lips' outer surfaces; 3 mm allowed).
  EXPECT_GT(boundary_edge_count(face.triangles), 50);
  std::map<std::pair<int, int>, int> edge_uses;
  for (Eigen::Index f = 0; f < face.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = face.triangles(f, k), b = face.triangles(f, (k + 1) % 3);
      ++edge_uses[{std::min(a, b), std::max(a, b)}];
    }
  std::set<int> boundary;
  for (const auto& [e, n] : edge_uses)
    if (n == 1) boundary.insert({e.first, e.second});
  ASSERT_GT(boundary.size(), 50u);
  double farthest = 0.0;
  for (const int v : boundary) {
    double nearest = 1e9;
    for (Part lip : {Part::upper_lip, Part::lower_lip}) {
      const Vertices& l = head().find(lip)->vertices_mm;
      nearest = std::min(nearest, (l.rowwise() - face.vertices_mm.row(v)).rowwise().norm().minCoeff());
    }
    farthest = std::max(farthest, nearest);
  }
  EXPECT_LT(farthest, 3.0) << "a boundary vertex of the face is far from the lips";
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
    if (roof == Part::hard_palate) { EXPECT_LT(clearance, 25.0) << "the tongue fills the mouth"; }
  }
}

// The palate's oral surface at the midline is VocalTractLab JD3's (docs/head.md, "The palate and the gum"): its
// ribs' heights above the incisal edge at their distance behind it, the front rib on the incisors' lingual gum line.
TEST(DefaultHead, PalateMidlineIsJD3s) {
  const PartMesh& p = *head().find(Part::hard_palate);
  const std::map<double, double> jd3 = {{-9.0, 9.5}, {-13.0, 15.0}, {-19.5, 22.0}, {-26.5, 24.0}, {-36.5, 22.3}};
  for (const auto& [x, z] : jd3) {
    double lowest = 1e9;
    for (Eigen::Index i = 0; i < p.vertices_mm.rows(); ++i)
      if (std::abs(p.vertices_mm(i, 1)) < 0.6 && std::abs(p.vertices_mm(i, 0) - x) < 0.5 && p.normals(i, 2) < -0.3)
        lowest = std::min(lowest, p.vertices_mm(i, 2));
    EXPECT_NEAR(lowest, z, 0.8) << "the palate's midline " << -x << " mm behind the incisal edge";
  }
}

// The upper gum covers the upper incisor's neck in front and behind, leaves its crown below the gum line bare, and
// in the midsagittal plane (where the mid view caps the cut by parity) no point lies inside both the gum and the
// palate's plate.
TEST(DefaultHead, UpperGumCoversTheIncisorsNeckAndNeverOverlapsThePalateAtTheMidline) {
  const PartMesh& p = *head().find(Part::hard_palate);
  auto inside = [&](double x, double z) { return winding_number(p.vertices_mm, p.triangles, Eigen::Vector3d(x, 0.0, z)); };
  EXPECT_NEAR(inside(0.6, 13.0), 1.0, 0.05) << "the labial gum, in front of the incisor";
  EXPECT_NEAR(inside(-7.2, 12.0), 1.0, 0.05) << "the lingual gum, behind it";
  EXPECT_NEAR(inside(-3.5, 15.0), 1.0, 0.05) << "over the incisor's root";
  EXPECT_NEAR(inside(-3.5, 5.0), 0.0, 0.05) << "the crown below the gum line is bare";
  EXPECT_NEAR(inside(-12.0, 16.0), 1.0, 0.05) << "the palate's plate behind the ridge";
  double most = 0.0, most_x = 0.0, most_z = 0.0;
  for (double x = -48.05; x <= 2.0; x += 0.5)
    for (double z = 5.05; z <= 30.0; z += 0.5)
      if (const double w = inside(x, z); w > most) most = w, most_x = x, most_z = z;
  EXPECT_LT(most, 1.5) << "a midline point inside two of the palate's shells: (" << most_x << ", 0, " << most_z << ")";
}

// The lower gum, its own part, covers the lower incisor's neck in front and behind (its gum line 9 mm below the
// edge at z = -1) and the mandible's top in front of the root, and leaves the crown bare.
TEST(DefaultHead, LowerGumCoversTheLowerIncisorsNeckAndTheMandiblesTop) {
  const PartMesh& g = *head().find(Part::lower_gum);
  const PartMesh& jaw = *head().find(Part::jaw);
  auto inside = [](const PartMesh& p, double x, double z) {
    return winding_number(p.vertices_mm, p.triangles, Eigen::Vector3d(x, 0.0, z));
  };
  EXPECT_NEAR(inside(g, -2.9, -12.5), 1.0, 0.05) << "the labial gum, in front of the incisor";
  EXPECT_NEAR(inside(g, -9.2, -12.0), 1.0, 0.05) << "the lingual gum, behind it";
  EXPECT_NEAR(inside(g, -6.0, -13.0), 1.0, 0.05) << "over the incisor's root";
  EXPECT_NEAR(inside(g, -6.0, -5.0), 0.0, 0.05) << "the crown above the gum line is bare";
  EXPECT_NEAR(inside(jaw, -1.5, -15.5), 1.0, 0.05) << "the mandible stands in front of the root there";
  EXPECT_NEAR(inside(g, -1.5, -15.5), 1.0, 0.05) << "and the gum covers it";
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
  // The condylar heads are the jaw's two highest shells; the hinge is within 10 mm of their midpoint and
  // the axis runs through both (within 5 degrees).
  const PartMesh& jaw = *head().find(Part::jaw);
  std::vector<Eigen::Vector3d> centroids;
  for (const Triangles& shell : components(jaw.triangles, jaw.vertices_mm.rows())) {
    std::set<int> vs(shell.data(), shell.data() + shell.size());
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const int v : vs) c += jaw.vertices_mm.row(v).transpose();
    centroids.push_back(c / static_cast<double>(vs.size()));
  }
  ASSERT_GE(centroids.size(), 3u);
  std::sort(centroids.begin(), centroids.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.z() > b.z(); });
  const Eigen::Vector3d left = centroids[0], right = centroids[1];
  EXPECT_GT(std::abs(left.y() - right.y()), 60.0) << "the two highest shells are the two condyles";
  EXPECT_LT((head().jaw_hinge_mm - 0.5 * (left + right)).norm(), 10.0);
  EXPECT_NEAR(head().jaw_axis.norm(), 1.0, 1e-12);
  EXPECT_GT(std::abs(head().jaw_axis.dot((left - right).normalized())), std::cos(5.0 * 3.14159265358979 / 180.0));
}

// At rest the tongue lies lingual to the lower teeth and above the mandible: no tongue vertex is inside a
// lower tooth or a jaw shell (winding number > 0.5) deeper than 0.5 mm (depth taken as the distance to the
// shell's nearest vertex, an over-estimate on coarse shells). Measured: none inside either.
TEST(DefaultHead, TongueClearOfLowerTeethAndJawAtRest) {
  const PartMesh& tongue = *head().find(Part::tongue);
  for (Part obstacle : {Part::lower_teeth, Part::jaw}) {
    const PartMesh& o = *head().find(obstacle);
    const std::vector<Triangles> shells = components(o.triangles, o.vertices_mm.rows());
    int inside = 0, deep = 0;
    double deepest = 0.0;
    for (Eigen::Index j = 0; j < tongue.vertices_mm.rows(); ++j) {
      const Eigen::Vector3d p = tongue.vertices_mm.row(j).transpose();
      bool in = false;
      for (const Triangles& shell : shells) in = in || winding_number(o.vertices_mm, shell, p) > 0.5;
      if (!in) continue;
      ++inside;
      const double depth = (o.vertices_mm.rowwise() - p.transpose()).rowwise().norm().minCoeff();
      deepest = std::max(deepest, depth);
      if (depth > 0.5) ++deep;
    }
    std::cout << part_infos()[static_cast<std::size_t>(obstacle)].name << ": " << inside << " of " << tongue.vertices_mm.rows()
              << " tongue vertices inside, " << deep << " deeper than 0.5 mm, deepest " << deepest << " mm\n";
    EXPECT_EQ(deep, 0) << part_infos()[static_cast<std::size_t>(obstacle)].name;
  }
}

// The side view through the semi-transparent skin shows the tongue: a property of the whole picture.
TEST(DefaultHead, SideViewShowsTongueThroughSkin) {
  // Rendered with and without the tongue: the pixels that change are the tongue seen through the skin, and
  // they are redder with it (the tongue's colour is the reddest part's). Teeth, jaw and ramus hide most of
  // it from the side; at least 300 such pixels (75 mm^2 at 0.5 mm per pixel) show (490 measured).
  const testing::Image img = testing::render(head(), Eigen::Vector3d::UnitY(), Eigen::Vector3d(-40, 0, 50), 0.5, 480, 560);
  std::vector<Part> others;
  for (const PartMesh& m : head().parts)
    if (m.part != Part::tongue) others.push_back(m.part);
  const testing::Image without = testing::render(head(), Eigen::Vector3d::UnitY(), Eigen::Vector3d(-40, 0, 50), 0.5, 480, 560, others);
  ASSERT_EQ(img.rgb.size(), without.rgb.size());
  int tongue_pixels = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.at(x, y), w = without.at(x, y);
      const int redness = c[0] - (c[1] + c[2]) / 2, redness_without = w[0] - (w[1] + w[2]) / 2;
      if (c != w && redness > redness_without + 10) ++tongue_pixels;
    }
  EXPECT_GT(tongue_pixels, 300);
  if (const char* dir = std::getenv("FAYIN_MESH_PREVIEW_DIR")) testing::write_png(img, std::filesystem::path(dir) / "side.png");
}

}  // namespace
}  // namespace fayin::mesh
