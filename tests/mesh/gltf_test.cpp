#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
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

// Three frames: the tongue moves up by f mm in frame f, the jaw drops its x by 2 f mm; others static.
ClipFrames small_clip() {
  ClipFrames c;
  c.fps = 100.0;
  for (int f = 0; f < 3; ++f) {
    std::vector<Vertices> parts(head().parts.size());
    for (std::size_t i = 0; i < head().parts.size(); ++i) {
      const PartMesh& m = head().parts[i];
      if (m.part == Part::tongue) parts[i] = m.vertices_mm.rowwise() + Eigen::RowVector3d(0, 0, f);
      if (m.part == Part::jaw) parts[i] = m.vertices_mm.rowwise() + Eigen::RowVector3d(-2.0 * f, 0, 0);
    }
    c.positions.push_back(std::move(parts));
  }
  return c;
}

std::size_t index_of(Part p) {
  for (std::size_t i = 0; i < head().parts.size(); ++i)
    if (head().parts[i].part == p) return i;
  return head().parts.size();
}

TEST(AnimatedGlb, MorphTargetsPerFrameAndAStepWeightsChannel) {
  auto bytes = write_animated_glb(head(), small_clip());
  ASSERT_TRUE(bytes.has_value()) << bytes.error().message;
  const testing::GlbReport r = testing::validate_glb(*bytes);
  for (const std::string& p : r.problems) ADD_FAILURE() << p;
  ASSERT_TRUE(r.json.contains("animations"));
  const auto& anim = r.json["animations"][0];
  ASSERT_EQ(anim["channels"].size(), 2u);  // tongue and jaw
  const auto& sampler = anim["samplers"][0];
  EXPECT_EQ(sampler["interpolation"], "STEP");
  const auto& times = r.json["accessors"][sampler["input"].get<std::size_t>()];
  EXPECT_EQ(times["count"], 3);
  EXPECT_FLOAT_EQ(times["max"][0].get<float>(), 0.02f);  // frame 2 at 2 / 100 s
  for (const auto& c : anim["channels"]) {
    const auto& node = r.json["nodes"][c["target"]["node"].get<std::size_t>()];
    const auto& mesh = r.json["meshes"][node["mesh"].get<std::size_t>()];
    EXPECT_EQ(mesh["primitives"][0]["targets"].size(), 3u);
    const std::string name = node["name"].get<std::string>();
    EXPECT_TRUE(name == "tongue" || name == "jaw") << name;
    // Frame 2's delta is the displacement: tongue +2 mm in z, jaw -4 mm in x, exactly (float32).
    const auto& t2 = r.json["accessors"][mesh["primitives"][0]["targets"][2]["POSITION"].get<std::size_t>()];
    const std::vector<double> expect = name == "tongue" ? std::vector<double>{0, 0, 2} : std::vector<double>{-4, 0, 0};
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(t2["min"][k].get<double>(), expect[static_cast<std::size_t>(k)], 1e-5);
      EXPECT_NEAR(t2["max"][k].get<double>(), expect[static_cast<std::size_t>(k)], 1e-5);
    }
  }
  // Static parts carry no targets; the rest pose reads back as write_glb's.
  const auto& face_mesh = r.json["meshes"][0];
  EXPECT_FALSE(face_mesh["primitives"][0].contains("targets"));
  auto back = read_glb(*bytes, "clip.glb");
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_LT((back->parts[index_of(Part::tongue)].vertices_mm - head().parts[index_of(Part::tongue)].vertices_mm).cwiseAbs().maxCoeff(),
            1e-4);
}

TEST(AnimatedGlb, RejectsInconsistentClips) {
  ClipFrames c = small_clip();
  c.fps = 0;
  EXPECT_FALSE(write_animated_glb(head(), c).has_value());
  c = small_clip();
  c.positions[1][index_of(Part::tongue)].conservativeResize(10, 3);
  EXPECT_FALSE(write_animated_glb(head(), c).has_value());
  c = small_clip();
  c.positions[2][index_of(Part::jaw)](0, 0) = std::numeric_limits<double>::quiet_NaN();
  auto r = write_animated_glb(head(), c);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("non-finite"), std::string::npos) << r.error().message;
  c = small_clip();
  c.positions[1][index_of(Part::face)] = head().parts[index_of(Part::face)].vertices_mm;  // moves only in frame 1
  EXPECT_FALSE(write_animated_glb(head(), c).has_value());
  c.positions.clear();
  EXPECT_FALSE(write_animated_glb(head(), c).has_value());
}

// A glb around a given JSON text (and an optional BIN chunk).
std::string glb_with_json(std::string text, const std::string& bin = std::string(16, '\0')) {
  while (text.size() % 4 != 0) text.push_back(' ');
  std::string out;
  auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(kGlbMagic);
  u32(2);
  u32(static_cast<std::uint32_t>(28 + text.size() + bin.size()));
  u32(static_cast<std::uint32_t>(text.size()));
  u32(kGlbChunkJson);
  out += text;
  u32(static_cast<std::uint32_t>(bin.size()));
  u32(kGlbChunkBin);
  out += bin;
  return out;
}

TEST(AnimatedGlb, ValidatorCatchesBadMorphData) {
  auto bytes = write_animated_glb(head(), small_clip());
  ASSERT_TRUE(bytes.has_value());
  testing::GlbReport r = testing::validate_glb(*bytes);
  ASSERT_TRUE(r.problems.empty());
  // Re-pack the JSON with one change and check the validator objects.
  auto repack = [&](const nlohmann::json& doc) { return testing::validate_glb(glb_with_json(doc.dump(), std::string(r.bin))).problems; };
  EXPECT_TRUE(repack(r.json).empty());
  nlohmann::json d = r.json;
  const std::size_t tongue_mesh = d["nodes"][index_of(Part::tongue)]["mesh"].get<std::size_t>();
  d["meshes"][tongue_mesh]["weights"].push_back(0.0);
  EXPECT_FALSE(repack(d).empty()) << "weights length != targets";
  d = r.json;
  d["accessors"][d["animations"][0]["samplers"][0]["output"].get<std::size_t>()]["count"] = 6;
  EXPECT_FALSE(repack(d).empty()) << "output count != input count x targets";
  d = r.json;
  const std::size_t t1 = d["meshes"][tongue_mesh]["primitives"][0]["targets"][1]["POSITION"].get<std::size_t>();
  d["accessors"][t1]["max"][2] = 5.0;
  EXPECT_FALSE(repack(d).empty()) << "target max != data";
  d = r.json;
  d["accessors"][0]["min"][0] = -1e9;
  EXPECT_FALSE(repack(d).empty()) << "POSITION min != data";
}

std::string one_tongue(const std::string& accessor, const std::string& view = R"({"buffer":0,"byteOffset":0,"byteLength":16})") {
  return R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":16}],"bufferViews":[)" + view + R"(],"accessors":[)" + accessor +
         R"(],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":0}]}],"nodes":[{"name":"tongue","mesh":0}]})";
}

TEST(Glb, ReaderRejectsDeepNestingWithoutRecursing) {
  const std::size_t depth = 100000;
  auto r = read_glb(glb_with_json(std::string(depth, '[') + std::string(depth, ']')), "deep.glb");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("deep.glb: JSON chunk: nested deeper than 64 levels"), std::string::npos) << r.error().message;
}

TEST(Glb, ReaderRejectsAccessorsThatWouldOverflow) {
  // count * 12 wraps around 2^64 to a small number: must be refused before the multiplication.
  for (const std::string& count : {std::string("1537228672809129302"), std::string("16777217"), std::string("2"), std::string("-1")}) {
    auto r =
        read_glb(glb_with_json(one_tongue(R"({"bufferView":0,"componentType":5126,"count":)" + count + R"(,"type":"VEC3"})")), "big.glb");
    ASSERT_FALSE(r.has_value()) << count;
    EXPECT_NE(r.error().message.find("big.glb: "), std::string::npos) << r.error().message;
  }
  // A view offset near 2^64 must not wrap either.
  auto r = read_glb(glb_with_json(one_tongue(R"({"bufferView":0,"componentType":5126,"count":1,"type":"VEC3"})",
                                             R"({"buffer":0,"byteOffset":18446744073709551612,"byteLength":16})")),
                    "off.glb");
  EXPECT_FALSE(r.has_value());
}

TEST(Glb, ReaderRejectsViewsPastTheDeclaredBuffer) {
  // The BIN chunk holds 16 bytes and the view 16; buffer 0 declares its byteLength. With 16 the POSITION accessor
  // (12 bytes) passes and the reader goes on to the indices; with less, or no integer within the chunk, it stops
  // at the buffer (tinygltf refuses these too, docs/head.md "Kept libraries").
  auto read_with = [](const std::string& declared) {
    std::string text = one_tongue(R"({"bufferView":0,"componentType":5126,"count":1,"type":"VEC3"})");
    text.replace(text.find(R"("buffers":[{"byteLength":16}])"), 29, R"("buffers":[{"byteLength":)" + declared + "}]");
    return read_glb(glb_with_json(text), "buf.glb");
  };
  auto control = read_with("16");
  ASSERT_FALSE(control.has_value());
  EXPECT_NE(control.error().message.find("indices must be"), std::string::npos) << control.error().message;
  for (const std::string& declared :
       {std::string("0"), std::string("8"), std::string("20"), std::string("\"16\""), std::string("-1"), std::string("16.0")}) {
    auto r = read_with(declared);
    ASSERT_FALSE(r.has_value()) << declared;
    EXPECT_NE(r.error().message.find("buf.glb: "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("buffer"), std::string::npos) << declared << ": " << r.error().message;
    EXPECT_EQ(r.error().message.find("indices must be"), std::string::npos) << declared << ": " << r.error().message;
  }
}

TEST(Glb, ReaderRejectsNonIntegerIndices) {
  for (const std::string& ref : {std::string("0.5"), std::string("1e300"), std::string("\"0\""), std::string("-3")}) {
    std::string text = one_tongue(R"({"bufferView":0,"componentType":5126,"count":1,"type":"VEC3"})");
    text.replace(text.find(R"("POSITION":0)"), 12, R"("POSITION":)" + ref);
    auto r = read_glb(glb_with_json(text), "idx.glb");
    ASSERT_FALSE(r.has_value()) << ref;
    EXPECT_NE(r.error().message.find("idx.glb: "), std::string::npos);
  }
  // A landmark vertex given as a float.
  std::string bytes = write_glb(head());
  const auto report = testing::validate_glb(bytes);
  nlohmann::json d = report.json;
  d["scenes"][0]["extras"]["landmarks"][0]["vertex"] = 3.5;
  auto r = read_glb(glb_with_json(d.dump(), std::string(report.bin)), "lm.glb");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("landmark vertex"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace fayin::mesh
