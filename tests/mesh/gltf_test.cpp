#include <gtest/gtest.h>

#include <set>

#include "mesh/default_head.hpp"
#include "mesh/glb_validator.hpp"
#include "mesh/gltf.hpp"
#include "store/default_speaker.hpp"

namespace fayin::mesh {
namespace {

const Head& head() {
  static const Head h = default_head(store::default_speaker().value().rest_mm);
  return h;
}

TEST(Glb, ExportValidatesStructurally) {
  const std::string bytes = write_glb(head());
  const testing::GlbReport r = testing::validate_glb(bytes);
  for (const std::string& p : r.problems) ADD_FAILURE() << p;
  ASSERT_TRUE(r.json.is_object());
  // Part nodes are named as the parts, one per part, each with its own material; the face blends.
  std::set<std::string> nodes;
  for (const auto& n : r.json["nodes"])
    if (n.contains("mesh")) nodes.insert(n["name"].get<std::string>());
  std::set<std::string> parts;
  for (const PartInfo& p : part_infos()) parts.insert(std::string(p.name));
  EXPECT_EQ(nodes, parts);
  EXPECT_EQ(r.json["materials"].size(), parts.size());
  EXPECT_EQ(r.json["materials"][0]["alphaMode"], "BLEND");
  EXPECT_FALSE(r.json["materials"][1].contains("alphaMode"));
  EXPECT_EQ(r.json["scenes"][0]["extras"]["landmarks"].size(), static_cast<std::size_t>(synth::kSensorCount));
}

TEST(Glb, ValidatorCatchesCorruption) {
  std::string bytes = write_glb(head());
  std::string bad = bytes;
  bad[4] = 3;  // version
  EXPECT_FALSE(testing::validate_glb(bad).problems.empty());
  bad = bytes;
  bad.resize(bad.size() - 4);  // truncated BIN
  EXPECT_FALSE(testing::validate_glb(bad).problems.empty());
}

TEST(Glb, ReadBackGivesTheSameHead) {
  const std::string bytes = write_glb(head());
  auto back = read_glb(bytes, "head.glb");
  ASSERT_TRUE(back.has_value()) << back.error().message;
  ASSERT_EQ(back->parts.size(), head().parts.size());
  for (std::size_t i = 0; i < head().parts.size(); ++i) {
    const PartMesh& a = head().parts[i];
    const PartMesh& b = back->parts[i];
    EXPECT_EQ(a.part, b.part);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_LT((a.vertices_mm - b.vertices_mm).cwiseAbs().maxCoeff(), 1e-4);  // float32 in mm: < 0.1 um
    EXPECT_LT((a.normals - b.normals).cwiseAbs().maxCoeff(), 1e-6);
  }
  ASSERT_EQ(back->landmarks.size(), head().landmarks.size());
  for (std::size_t i = 0; i < head().landmarks.size(); ++i) {
    EXPECT_EQ(back->landmarks[i].vertex, head().landmarks[i].vertex);
    EXPECT_EQ(back->landmarks[i].part, head().landmarks[i].part);
  }
  EXPECT_TRUE(back->jaw_hinge_mm.isApprox(head().jaw_hinge_mm));
  EXPECT_EQ(back->name, "default");
}

TEST(Glb, ReaderRejectsMalformedFiles) {
  const std::string bytes = write_glb(head());
  EXPECT_FALSE(read_glb(bytes.substr(0, 10), "short.glb").has_value());
  std::string bad = bytes;
  bad[0] = 'x';
  auto r = read_glb(bad, "bad.glb");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("bad.glb"), std::string::npos);
  EXPECT_NE(r.error().message.find("magic"), std::string::npos);
}

}  // namespace
}  // namespace fayin::mesh
