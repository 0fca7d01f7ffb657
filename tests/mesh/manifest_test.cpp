// Heads from files: the MakeHuman manifest (when ../shared is present) and a small hand-made manifest.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <filesystem>
#include <fstream>

#include "mesh/default_head.hpp"
#include "mesh/geometry.hpp"
#include "mesh/glb_validator.hpp"
#include "mesh/gltf.hpp"
#include "mesh/manifest.hpp"
#include "mesh/render.hpp"
#include "store/default_speaker.hpp"

namespace fayin::mesh {
namespace {

const std::filesystem::path kAssets = std::filesystem::path(::fayin::testing::shared_dir()) / "assets" / "makehuman";
const std::filesystem::path kManifest = std::filesystem::path(::fayin::testing::source_dir()) / "data" / "heads" / "makehuman.json";

synth::Pose rest_pose() { return store::default_speaker().value().rest_mm; }

TEST(Manifest, MakeHumanLoadsAndRegisters) {
  if (!std::filesystem::exists(kAssets / "mh_head_cut.obj")) GTEST_SKIP() << "no " << kAssets << " (../shared absent)";
  auto loaded = load_head_manifest(kManifest, kAssets, rest_pose());
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  const Head& h = loaded->head;
  std::cout << "makehuman: " << h.vertex_count() << " vertices; registration " << loaded->registration_pairs << " pairs, scale "
            << loaded->registration_scale << " mm/unit, rms " << loaded->registration_rms_mm << " mm, max " << loaded->registration_max_mm
            << " mm\n";
  for (int s = 0; s < synth::kSensorCount; ++s)
    std::cout << "  landmark " << synth::articulatory_sensors()[static_cast<std::size_t>(s)].role << " before pinning "
              << loaded->landmark_error_mm[static_cast<std::size_t>(s)] << " mm\n";
  // MakeHuman is in decimetres: the fitted scale is near 100 mm per unit, the residual a few mm.
  EXPECT_NEAR(loaded->registration_scale, 100.0, 15.0);
  EXPECT_LT(loaded->registration_rms_mm, 5.0);
  EXPECT_LT(loaded->registration_max_mm, 10.0);
  // y up became z up: the skin's top is high above the mouth, its nose in front.
  const PartMesh& face = *h.find(Part::face);
  EXPECT_GT(face.vertices_mm.col(2).maxCoeff(), 150.0);
  EXPECT_GT(face.vertices_mm.col(0).maxCoeff(), 15.0);
  EXPECT_NEAR(face.vertices_mm.col(1).maxCoeff() - face.vertices_mm.col(1).minCoeff(), 165.0, 30.0);
  // Velum, palate and jaw come from the procedural head; lips are the face's.
  for (Part p : {Part::velum, Part::hard_palate, Part::jaw}) {
    EXPECT_NE(std::find(loaded->procedural_parts.begin(), loaded->procedural_parts.end(), p), loaded->procedural_parts.end());
    EXPECT_NE(h.find(p), nullptr);
  }
  EXPECT_EQ(h.find(Part::upper_lip), nullptr);
  EXPECT_NE(h.find(Part::tongue), nullptr);
  // Landmarks pinned to the rest pose.
  ASSERT_EQ(h.landmarks.size(), static_cast<std::size_t>(synth::kSensorCount));
  for (const Landmark& l : h.landmarks)
    EXPECT_LT(
        (Eigen::Vector3d(h.find(l.part)->vertices_mm.row(l.vertex)) - Eigen::Vector3d(rest_pose().row(static_cast<int>(l.sensor)))).norm(),
        1e-9);
  // It exports like any head.
  EXPECT_TRUE(testing::validate_glb(write_glb(h)).problems.empty());
  if (const char* dir = std::getenv("FAYIN_MESH_PREVIEW_DIR")) {
    testing::write_png(testing::render(h, Eigen::Vector3d::UnitY(), Eigen::Vector3d(-40, 0, 50), 0.5, 480, 560),
                       std::filesystem::path(dir) / "mh_side.png");
    testing::write_png(testing::render(h, -Eigen::Vector3d::UnitX(), Eigen::Vector3d(-40, 0, 50), 0.5, 480, 560),
                       std::filesystem::path(dir) / "mh_front.png");
  }
}

class ManifestFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("fayin_manifest_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    // A tetrahedron-ish "tongue" in decimetres, y up, z forward.
    std::ofstream(dir_ / "t.obj") << "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& text) {
    const auto p = dir_ / "m.json";
    std::ofstream(p) << text;
    return p;
  }
  std::filesystem::path dir_;
};

TEST_F(ManifestFiles, RecoversAKnownSimilarity) {
  // Pairs made with scale 100, y up -> z up, z forward -> x forward, translation (5, 0, -3): exact fit.
  auto map = [](double x, double y, double z) {
    return "[" + std::to_string(100 * z + 5) + "," + std::to_string(100 * x) + "," + std::to_string(100 * y - 3) + "]";
  };
  const std::string m = R"({"parts":[{"part":"tongue","file":"t.obj"}],"landmarks":[{"sensor":"tongue_tip","part":"tongue","vertex":3}],
    "registration":{"pairs":[{"part":"tongue","vertex":0,"target_mm":)" +
                        map(0, 0, 0) + R"(},{"part":"tongue","vertex":1,"target_mm":)" + map(0.1, 0, 0) +
                        R"(},{"part":"tongue","vertex":2,"target_mm":)" + map(0, 0.1, 0) + R"(},{"part":"tongue","vertex":3,"target_mm":)" +
                        map(0, 0, 0.1) + R"(}]},"pin_radius_mm":0})";
  auto loaded = load_head_manifest(write(m), dir_, rest_pose());
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_NEAR(loaded->registration_scale, 100.0, 1e-6);
  EXPECT_LT(loaded->registration_rms_mm, 1e-6);
  const PartMesh& t = *loaded->head.find(Part::tongue);
  EXPECT_LT((Eigen::Vector3d(t.vertices_mm.row(3)) - Eigen::Vector3d(15, 0, -3)).norm(), 1e-6);
  EXPECT_EQ(loaded->procedural_parts.size(), static_cast<std::size_t>(kPartCount - 1));
}

TEST_F(ManifestFiles, ErrorsNameTheManifestAndTheProblem) {
  auto r = load_head_manifest(write(R"({"parts":[{"part":"nose","file":"t.obj"}],"landmarks":[],"registration":{"pairs":[]}})"), dir_,
                              rest_pose());
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("m.json"), std::string::npos);
  EXPECT_NE(r.error().message.find("unknown part 'nose'"), std::string::npos);
  r = load_head_manifest(write(R"({"parts":[{"part":"tongue","file":"missing.obj"}],"landmarks":[],"registration":{"pairs":[]}})"), dir_,
                         rest_pose());
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("missing.obj: cannot open"), std::string::npos);
  r = load_head_manifest(write(R"({"parts":[{"part":"tongue","file":"t.obj"}],"landmarks":[],"registration":{"pairs":[]}})"), dir_,
                         rest_pose());
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("at least 4 pairs"), std::string::npos);
}

// A manifest over t.obj with the given registration pairs (JSON array text).
std::string with_pairs(const std::string& pairs) {
  return R"({"parts":[{"part":"tongue","file":"t.obj"}],"landmarks":[{"sensor":"tongue_tip","part":"tongue","vertex":3}],
    "registration":{"pairs":)" +
         pairs + R"(},"pin_radius_mm":0})";
}

std::string pair(int vertex, const std::string& target) {
  return R"({"part":"tongue","vertex":)" + std::to_string(vertex) + R"(,"target_mm":)" + target + "}";
}

TEST_F(ManifestFiles, RejectsDegenerateRegistrations) {
  struct Case {
    std::string pairs, expected;
  };
  const std::vector<Case> cases = {
      // All targets at one point: the fitted scale is 0.
      {"[" + pair(0, "[1,2,3]") + "," + pair(1, "[1,2,3]") + "," + pair(2, "[1,2,3]") + "," + pair(3, "[1,2,3]") + "]",
       "coincident or collinear"},
      // Targets on a line: the rotation about it is undetermined.
      {"[" + pair(0, "[0,0,0]") + "," + pair(1, "[10,0,0]") + "," + pair(2, "[20,0,0]") + "," + pair(3, "[30,0,0]") + "]",
       "coincident or collinear"},
      // The same source vertex four times.
      {"[" + pair(1, "[0,0,0]") + "," + pair(1, "[10,0,0]") + "," + pair(1, "[0,10,0]") + "," + pair(1, "[0,0,10]") + "]",
       "coincident or collinear"},
  };
  for (const Case& c : cases) {
    auto r = load_head_manifest(write(with_pairs(c.pairs)), dir_, rest_pose());
    ASSERT_FALSE(r.has_value()) << c.pairs;
    EXPECT_NE(r.error().message.find("m.json"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
  }
}

TEST_F(ManifestFiles, VertexIndicesMustBeIntegersInRange) {
  const std::string ok = "[" + pair(0, "[0,0,0]") + "," + pair(1, "[10,0,0]") + "," + pair(2, "[0,10,0]") + ",";
  for (const std::string& bad : {std::string(R"({"part":"tongue","vertex":1.5,"target_mm":[0,0,10]})"),
                                 std::string(R"({"part":"tongue","vertex":1e300,"target_mm":[0,0,10]})"),
                                 std::string(R"({"part":"tongue","vertex":-1,"target_mm":[0,0,10]})"),
                                 std::string(R"({"part":"tongue","vertex":4294967299,"target_mm":[0,0,10]})")}) {
    auto r = load_head_manifest(write(with_pairs(ok + bad + "]")), dir_, rest_pose());
    ASSERT_FALSE(r.has_value()) << bad;
    EXPECT_NE(r.error().message.find("m.json"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("vertex"), std::string::npos) << r.error().message;
  }
}

TEST_F(ManifestFiles, RejectsDeeplyNestedJson) {
  const std::size_t depth = 100000;
  auto r = load_head_manifest(write(std::string(depth, '[') + std::string(depth, ']')), dir_, rest_pose());
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("nested deeper than 64 levels"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace fayin::mesh
