#include "mesh/gltf.hpp"

#include <Eigen/Geometry>
#include <bit>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "mesh/geometry.hpp"

namespace fayin::mesh {
namespace {

static_assert(std::endian::native == std::endian::little, "glb io assumes a little-endian host");

using nlohmann::json;

constexpr int kFloat = 5126, kUint32 = 5125, kUint16 = 5123, kUint8 = 5121;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;
// A glb larger than this is not a head; refusing it bounds what a hostile file can make us allocate.
constexpr std::size_t kMaxGlbBytes = std::size_t{1} << 30;
constexpr std::size_t kMaxJsonDepth = 64;

void pad_to_4(std::string& s, char fill) {
  while (s.size() % 4 != 0) s.push_back(fill);
}

void put_u32(std::string& s, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

std::uint32_t get_u32(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

// Appends a float32 VEC3 accessor (with its own bufferView) and returns its index.
int add_vec3(json& doc, std::string& bin, const Vertices& m) {
  const std::size_t offset = bin.size();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(m(i, k));
      char b[4];
      std::memcpy(b, &f, 4);
      bin.append(b, 4);
      lo[k] = std::min(lo[k], static_cast<double>(f));
      hi[k] = std::max(hi[k], static_cast<double>(f));
    }
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}, {"target", kArrayBuffer}});
  const int view = static_cast<int>(doc["bufferViews"].size()) - 1;
  doc["accessors"].push_back({{"bufferView", view},
                              {"componentType", kFloat},
                              {"count", m.rows()},
                              {"type", "VEC3"},
                              {"min", {lo.x(), lo.y(), lo.z()}},
                              {"max", {hi.x(), hi.y(), hi.z()}}});
  return static_cast<int>(doc["accessors"].size()) - 1;
}

int add_indices(json& doc, std::string& bin, const Triangles& t) {
  const std::size_t offset = bin.size();
  std::uint32_t lo = std::numeric_limits<std::uint32_t>::max(), hi = 0;
  for (Eigen::Index f = 0; f < t.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::uint32_t>(t(f, k));
      put_u32(bin, v);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  doc["bufferViews"].push_back(
      {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}, {"target", kElementArrayBuffer}});
  const int view = static_cast<int>(doc["bufferViews"].size()) - 1;
  doc["accessors"].push_back({{"bufferView", view},
                              {"componentType", kUint32},
                              {"count", 3 * t.rows()},
                              {"type", "SCALAR"},
                              {"min", {lo}},
                              {"max", {hi}}});
  return static_cast<int>(doc["accessors"].size()) - 1;
}

// EMA head frame to glTF's: glTF x = EMA y (left), y = EMA z (up), z = EMA x (anterior).
Eigen::Quaterniond ema_to_gltf() {
  Eigen::Matrix3d r;
  r << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return Eigen::Quaterniond(r);
}

std::size_t json_depth(const json& j) {
  if (!j.is_structured()) return 0;
  std::size_t d = 0;
  for (const auto& e : j) d = std::max(d, json_depth(e));
  return d + 1;
}

}  // namespace

std::string write_glb(const Head& head) {
  json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "fayin"}};
  doc["buffers"] = json::array();
  doc["bufferViews"] = json::array();
  doc["accessors"] = json::array();
  doc["meshes"] = json::array();
  doc["materials"] = json::array();
  doc["nodes"] = json::array();
  std::string bin;
  json children = json::array();
  for (const PartMesh& m : head.parts) {
    const PartInfo& info = part_infos()[static_cast<std::size_t>(m.part)];
    const int pos = add_vec3(doc, bin, m.vertices_mm);
    const Vertices normals = m.normals.rows() == m.vertices_mm.rows() ? m.normals : vertex_normals(m.vertices_mm, m.triangles);
    const int nrm = add_vec3(doc, bin, normals);
    const int idx = add_indices(doc, bin, m.triangles);
    json material = {{"name", info.name},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {info.rgba[0], info.rgba[1], info.rgba[2], info.rgba[3]}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.7}}}};
    if (info.rgba[3] < 1.0f) {
      material["alphaMode"] = "BLEND";
      material["doubleSided"] = true;
    }
    doc["materials"].push_back(material);
    const int mat = static_cast<int>(doc["materials"].size()) - 1;
    doc["meshes"].push_back(
        {{"name", info.name},
         {"primitives", {{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}, {"material", mat}, {"mode", kTriangles}}}}});
    doc["nodes"].push_back({{"name", info.name}, {"mesh", static_cast<int>(doc["meshes"].size()) - 1}});
    children.push_back(static_cast<int>(doc["nodes"].size()) - 1);
  }
  const Eigen::Quaterniond q = ema_to_gltf();
  doc["nodes"].push_back({{"name", "head"}, {"children", children}, {"rotation", {q.x(), q.y(), q.z(), q.w()}}, {"scale", {0.001, 0.001, 0.001}}});
  json landmarks = json::array();
  for (const Landmark& l : head.landmarks)
    landmarks.push_back({{"sensor", synth::articulatory_sensors()[static_cast<std::size_t>(l.sensor)].role},
                         {"part", part_infos()[static_cast<std::size_t>(l.part)].name},
                         {"vertex", l.vertex}});
  doc["scenes"] = {{{"name", head.name},
                    {"nodes", {static_cast<int>(doc["nodes"].size()) - 1}},
                    {"extras",
                     {{"fayin_head", head.name},
                      {"units", "mm"},
                      {"frame", "EMA head frame: x anterior, y left, z up, origin at the upper incisor edge"},
                      {"landmarks", landmarks},
                      {"jaw_hinge_mm", {head.jaw_hinge_mm.x(), head.jaw_hinge_mm.y(), head.jaw_hinge_mm.z()}},
                      {"jaw_axis", {head.jaw_axis.x(), head.jaw_axis.y(), head.jaw_axis.z()}}}}}};
  doc["scene"] = 0;
  pad_to_4(bin, '\0');
  doc["buffers"].push_back({{"byteLength", bin.size()}});
  std::string text = doc.dump();
  pad_to_4(text, ' ');
  std::string out;
  put_u32(out, kGlbMagic);
  put_u32(out, kGlbVersion);
  put_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_u32(out, kGlbChunkJson);
  out += text;
  put_u32(out, static_cast<std::uint32_t>(bin.size()));
  put_u32(out, kGlbChunkBin);
  out += bin;
  return out;
}

std::expected<Head, MeshError> read_glb(std::string_view bytes, std::string_view source) {
  auto fail = [&](const std::string& what) { return std::unexpected(MeshError{"mesh: " + std::string(source) + ": " + what}); };
  if (bytes.size() > kMaxGlbBytes) return fail("larger than 1 GiB");
  if (bytes.size() < 20) return fail("too short for a glb header");
  if (get_u32(bytes, 0) != kGlbMagic) return fail("not a glb file (bad magic)");
  if (get_u32(bytes, 4) != kGlbVersion) return fail("glb version " + std::to_string(get_u32(bytes, 4)) + ", expected 2");
  if (get_u32(bytes, 8) != bytes.size()) return fail("glb length field does not match the file size");
  const std::size_t json_len = get_u32(bytes, 12);
  if (get_u32(bytes, 16) != kGlbChunkJson || 20 + json_len > bytes.size()) return fail("first chunk is not a JSON chunk within the file");
  std::string_view bin;
  const std::size_t bin_at = 20 + json_len;
  if (bin_at + 8 <= bytes.size()) {
    const std::size_t bin_len = get_u32(bytes, bin_at);
    if (get_u32(bytes, bin_at + 4) != kGlbChunkBin || bin_at + 8 + bin_len > bytes.size()) return fail("bad BIN chunk");
    bin = bytes.substr(bin_at + 8, bin_len);
  }
  json doc;
  try {
    doc = json::parse(bytes.substr(20, json_len));
  } catch (const json::exception& e) {
    return fail(std::string("JSON chunk: ") + e.what());
  }
  if (json_depth(doc) > kMaxJsonDepth) return fail("JSON nested too deeply");
  Head head;
  try {
    auto accessor_bytes = [&](int index, int& component, std::size_t& count, int& width) -> std::expected<std::string_view, MeshError> {
      const json& a = doc.at("accessors").at(static_cast<std::size_t>(index));
      const json& v = doc.at("bufferViews").at(a.at("bufferView").get<std::size_t>());
      if (v.value("buffer", 0) != 0) return fail("only buffer 0 (the BIN chunk) is supported");
      component = a.at("componentType").get<int>();
      count = a.at("count").get<std::size_t>();
      const std::string type = a.at("type").get<std::string>();
      width = type == "VEC3" ? 3 : type == "SCALAR" ? 1 : 0;
      const std::size_t size = component == kFloat || component == kUint32 ? 4 : component == kUint16 ? 2 : component == kUint8 ? 1 : 0;
      if (width == 0 || size == 0) return fail("accessor " + std::to_string(index) + ": unsupported type");
      const std::size_t stride = v.value("byteStride", size * static_cast<std::size_t>(width));
      if (stride != size * static_cast<std::size_t>(width)) return fail("accessor " + std::to_string(index) + ": interleaved views are not supported");
      const std::size_t start = v.value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
      const std::size_t length = count * stride;
      if (start + length > bin.size() || v.value("byteOffset", std::size_t{0}) + v.at("byteLength").get<std::size_t>() > bin.size())
        return fail("accessor " + std::to_string(index) + " reaches past the buffer");
      return bin.substr(start, length);
    };
    for (const json& node : doc.at("nodes")) {
      if (!node.contains("mesh")) continue;
      const auto part = find_part(node.value("name", ""));
      if (!part) continue;
      if (head.find(*part) != nullptr) return fail("part '" + node.value("name", "") + "' appears twice");
      const json& prim = doc.at("meshes").at(node.at("mesh").get<std::size_t>()).at("primitives").at(0);
      if (prim.value("mode", kTriangles) != kTriangles) return fail("part '" + node.value("name", "") + "': not triangles");
      PartMesh m;
      m.part = *part;
      int comp = 0, width = 0;
      std::size_t count = 0;
      auto pos = accessor_bytes(prim.at("attributes").at("POSITION").get<int>(), comp, count, width);
      if (!pos) return std::unexpected(pos.error());
      if (comp != kFloat || width != 3) return fail("POSITION must be float32 VEC3");
      m.vertices_mm.resize(static_cast<Eigen::Index>(count), 3);
      for (std::size_t i = 0; i < 3 * count; ++i) {
        float f = 0;
        std::memcpy(&f, pos->data() + 4 * i, 4);
        m.vertices_mm(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = f;
      }
      auto idx = accessor_bytes(prim.at("indices").get<int>(), comp, count, width);
      if (!idx) return std::unexpected(idx.error());
      if (width != 1 || count % 3 != 0 || comp == kFloat) return fail("indices must be unsigned integer scalars, 3 per triangle");
      m.triangles.resize(static_cast<Eigen::Index>(count / 3), 3);
      for (std::size_t i = 0; i < count; ++i) {
        std::uint32_t v = 0;
        if (comp == kUint32) std::memcpy(&v, idx->data() + 4 * i, 4);
        if (comp == kUint16) {
          std::uint16_t s = 0;
          std::memcpy(&s, idx->data() + 2 * i, 2);
          v = s;
        }
        if (comp == kUint8) v = static_cast<unsigned char>((*idx)[i]);
        if (v >= static_cast<std::uint32_t>(m.vertices_mm.rows())) return fail("index " + std::to_string(v) + " out of range");
        m.triangles(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = static_cast<int>(v);
      }
      update_normals(m);
      if (prim.at("attributes").contains("NORMAL")) {
        auto nrm = accessor_bytes(prim.at("attributes").at("NORMAL").get<int>(), comp, count, width);
        if (!nrm) return std::unexpected(nrm.error());
        if (comp != kFloat || width != 3 || count != static_cast<std::size_t>(m.vertices_mm.rows())) return fail("NORMAL must be float32 VEC3, one per vertex");
        for (std::size_t i = 0; i < 3 * count; ++i) {
          float f = 0;
          std::memcpy(&f, nrm->data() + 4 * i, 4);
          m.normals(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = f;
        }
      }
      head.parts.push_back(std::move(m));
    }
    std::sort(head.parts.begin(), head.parts.end(), [](const PartMesh& a, const PartMesh& b) { return a.part < b.part; });
    const json extras = doc.contains("scenes") && !doc["scenes"].empty() ? doc["scenes"][0].value("extras", json::object()) : json::object();
    head.name = extras.value("fayin_head", std::string(source));
    if (extras.contains("jaw_hinge_mm")) {
      const auto h = extras["jaw_hinge_mm"].get<std::vector<double>>();
      if (h.size() == 3) head.jaw_hinge_mm = Eigen::Vector3d(h[0], h[1], h[2]);
    }
    if (extras.contains("jaw_axis")) {
      const auto a = extras["jaw_axis"].get<std::vector<double>>();
      if (a.size() == 3) head.jaw_axis = Eigen::Vector3d(a[0], a[1], a[2]);
    }
    for (const json& l : extras.value("landmarks", json::array())) {
      const auto sensor = synth::find_sensor(l.at("sensor").get<std::string>());
      const auto part = find_part(l.at("part").get<std::string>());
      if (!sensor || !part) return fail("landmark names an unknown sensor or part");
      const PartMesh* m = head.find(*part);
      const int v = l.at("vertex").get<int>();
      if (m == nullptr || v < 0 || v >= m->vertices_mm.rows()) return fail("landmark vertex out of range");
      head.landmarks.push_back({*sensor, *part, v});
    }
  } catch (const json::exception& e) {
    return fail(std::string("glTF structure: ") + e.what());
  }
  if (head.parts.empty()) return fail("no node is named as a head part");
  return head;
}

}  // namespace fayin::mesh
