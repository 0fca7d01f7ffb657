#include "mesh/gltf.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>

#include "mesh/geometry.hpp"
#include "mesh/json_parse.hpp"

namespace fayin::mesh {
namespace {

static_assert(std::endian::native == std::endian::little, "glb io assumes a little-endian host");

using nlohmann::json;

constexpr int kFloat = 5126, kUint32 = 5125, kUint16 = 5123, kUint8 = 5121;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;
// More vertices (or indices) than this in one part is not a head part; bounds the allocation per accessor.
constexpr std::size_t kMaxAccessorCount = std::size_t{1} << 24;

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
  doc["accessors"].push_back(
      {{"bufferView", view}, {"componentType", kUint32}, {"count", 3 * t.rows()}, {"type", "SCALAR"}, {"min", {lo}}, {"max", {hi}}});
  return static_cast<int>(doc["accessors"].size()) - 1;
}

// EMA head frame to glTF's: glTF x = EMA y (left), y = EMA z (up), z = EMA x (anterior).
Eigen::Quaterniond ema_to_gltf() {
  Eigen::Matrix3d r;
  r << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return Eigen::Quaterniond(r);
}

// A JSON index (accessor, bufferView, mesh, vertex): an integer in [0, limit), never a float converted.
std::optional<std::size_t> json_index(const json& j, std::size_t limit) {
  if (!j.is_number_integer()) return std::nullopt;
  const auto v = j.get<std::int64_t>();
  if (v < 0 || static_cast<std::uint64_t>(v) >= limit) return std::nullopt;
  return static_cast<std::size_t>(v);
}

}  // namespace

namespace {

// The meshes, materials, nodes and scene of write_glb into doc and bin; the mesh index of head.parts[i] is
// mesh_of[i].
void add_head(json& doc, std::string& bin, const Head& head, std::vector<int>& mesh_of) {
  doc["asset"] = {{"version", "2.0"}, {"generator", "fayin"}};
  doc["buffers"] = json::array();
  doc["bufferViews"] = json::array();
  doc["accessors"] = json::array();
  doc["meshes"] = json::array();
  doc["materials"] = json::array();
  doc["nodes"] = json::array();
  json children = json::array();
  for (const PartMesh& m : head.parts) {
    const PartInfo& info = part_infos()[static_cast<std::size_t>(m.part)];
    const int pos = add_vec3(doc, bin, m.vertices_mm);
    const Vertices normals = m.normals.rows() == m.vertices_mm.rows() ? m.normals : vertex_normals(m.vertices_mm, m.triangles);
    const int nrm = add_vec3(doc, bin, normals);
    const int idx = add_indices(doc, bin, m.triangles);
    json material = {{"name", info.name},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {info.rgba[0], info.rgba[1], info.rgba[2], info.rgba[3]}},
                       {"metallicFactor", 0.0},
                       {"roughnessFactor", 0.7}}}};
    if (info.rgba[3] < 1.0f) {
      material["alphaMode"] = "BLEND";
      material["doubleSided"] = true;
    }
    doc["materials"].push_back(material);
    const int mat = static_cast<int>(doc["materials"].size()) - 1;
    doc["meshes"].push_back(
        {{"name", info.name},
         {"primitives",
          {{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}, {"material", mat}, {"mode", kTriangles}}}}});
    mesh_of.push_back(static_cast<int>(doc["meshes"].size()) - 1);
    doc["nodes"].push_back({{"name", info.name}, {"mesh", static_cast<int>(doc["meshes"].size()) - 1}});
    children.push_back(static_cast<int>(doc["nodes"].size()) - 1);
  }
  const Eigen::Quaterniond q = ema_to_gltf();
  doc["nodes"].push_back(
      {{"name", "head"}, {"children", children}, {"rotation", {q.x(), q.y(), q.z(), q.w()}}, {"scale", {0.001, 0.001, 0.001}}});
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
}

// A float32 SCALAR accessor (with its own bufferView, no target: animation data) with min/max.
int add_scalars(json& doc, std::string& bin, const std::vector<float>& values) {
  const std::size_t offset = bin.size();
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const float f : values) {
    char b[4];
    std::memcpy(b, &f, 4);
    bin.append(b, 4);
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}});
  const int view = static_cast<int>(doc["bufferViews"].size()) - 1;
  doc["accessors"].push_back(
      {{"bufferView", view}, {"componentType", kFloat}, {"count", values.size()}, {"type", "SCALAR"}, {"min", {lo}}, {"max", {hi}}});
  return static_cast<int>(doc["accessors"].size()) - 1;
}

std::string pack_glb(json& doc, std::string& bin) {
  pad_to_4(bin, '\0');
  doc["buffers"].push_back({{"byteLength", bin.size()}});
  std::string text = doc.dump();
  pad_to_4(text, ' ');
  std::string out;
  out.reserve(28 + text.size() + bin.size());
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

}  // namespace

std::string write_glb(const Head& head) {
  json doc;
  std::string bin;
  std::vector<int> mesh_of;
  add_head(doc, bin, head, mesh_of);
  return pack_glb(doc, bin);
}

std::expected<std::string, MeshError> write_animated_glb(const Head& rest, const ClipFrames& clip) {
  auto fail = [](const std::string& what) { return std::unexpected(MeshError{"mesh: animated glb: " + what}); };
  if (!std::isfinite(clip.fps) || clip.fps <= 0.0) return fail("fps must be finite and > 0");
  const std::size_t frames = clip.positions.size();
  if (frames == 0) return fail("no frames");
  if (frames > kMaxAnimatedFrames) return fail(std::to_string(frames) + " frames, at most " + std::to_string(kMaxAnimatedFrames));
  std::vector<std::size_t> moving;
  for (std::size_t i = 0; i < rest.parts.size(); ++i)
    if (clip.positions[0].size() == rest.parts.size() && clip.positions[0][i].rows() > 0) moving.push_back(i);
  std::size_t bytes = rest.vertex_count() * 24 + frames * frames * 4;
  for (std::size_t f = 0; f < frames; ++f) {
    if (clip.positions[f].size() != rest.parts.size())
      return fail("frame " + std::to_string(f) + " has " + std::to_string(clip.positions[f].size()) + " parts, the head " +
                  std::to_string(rest.parts.size()));
    for (std::size_t i = 0; i < rest.parts.size(); ++i) {
      const Vertices& p = clip.positions[f][i];
      const bool moves = std::find(moving.begin(), moving.end(), i) != moving.end();
      if (!moves && p.rows() == 0) continue;
      const std::string name(part_infos()[static_cast<std::size_t>(rest.parts[i].part)].name);
      if (!moves || p.rows() != rest.parts[i].vertices_mm.rows())
        return fail("frame " + std::to_string(f) + ": " + name + " has " + std::to_string(p.rows()) +
                    " vertices, frame 0 and the rest disagree");
      if (!p.allFinite()) return fail("frame " + std::to_string(f) + ": " + name + " has a non-finite position");
      bytes += static_cast<std::size_t>(p.rows()) * 12;
    }
  }
  if (bytes > kMaxGlbBytes) return fail("the clip would be larger than 1 GiB");
  json doc;
  std::string bin;
  bin.reserve(bytes);
  std::vector<int> mesh_of;
  add_head(doc, bin, rest, mesh_of);
  if (moving.empty()) return pack_glb(doc, bin);
  std::vector<float> times(frames), weights(frames * frames, 0.0f);
  for (std::size_t f = 0; f < frames; ++f) {
    times[f] = static_cast<float>(static_cast<double>(f) / clip.fps);
    weights[f * frames + f] = 1.0f;  // key f: target f fully on, every other off
  }
  const int input = add_scalars(doc, bin, times);
  const int output = add_scalars(doc, bin, weights);
  json samplers = json::array(), channels = json::array();
  samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "STEP"}});
  for (const std::size_t i : moving) {
    const PartMesh& m = rest.parts[i];
    json targets = json::array();
    for (std::size_t f = 0; f < frames; ++f) {
      const Vertices delta = clip.positions[f][i] - m.vertices_mm;
      targets.push_back({{"POSITION", add_vec3(doc, bin, delta)}});
    }
    json& mesh = doc["meshes"][static_cast<std::size_t>(mesh_of[i])];
    mesh["primitives"][0]["targets"] = targets;
    mesh["weights"] = std::vector<float>(frames, 0.0f);
    // Node i is part i's (add_head numbers nodes as parts).
    channels.push_back({{"sampler", 0}, {"target", {{"node", static_cast<int>(i)}, {"path", "weights"}}}});
  }
  doc["animations"] = {{{"name", "clip"}, {"samplers", samplers}, {"channels", channels}}};
  return pack_glb(doc, bin);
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
  auto parsed = parse_json_bounded(bytes.substr(20, json_len));
  if (!parsed) return fail("JSON chunk: " + parsed.error());
  const json doc = std::move(*parsed);
  Head head;
  try {
    auto accessor_bytes = [&](const json& ref, int& component, std::size_t& count,
                              int& width) -> std::expected<std::string_view, MeshError> {
      const auto found = json_index(ref, doc.at("accessors").size());
      if (!found) return fail("an accessor reference is not an index of an accessor");
      const std::size_t index = *found;
      const json& a = doc.at("accessors").at(static_cast<std::size_t>(index));
      const auto view = json_index(a.at("bufferView"), doc.at("bufferViews").size());
      if (!view) return fail("accessor " + std::to_string(index) + ": bufferView is not an index of a buffer view");
      const json& v = doc.at("bufferViews").at(*view);
      if (v.value("buffer", 0) != 0) return fail("only buffer 0 (the BIN chunk) is supported");
      // Buffer 0 is as long as its byteLength says, which the BIN chunk may exceed (padding): views must lie within it.
      const auto buffer_length = json_index(doc.at("buffers").at(0).at("byteLength"), bin.size() + 1);
      if (!buffer_length) return fail("buffer 0: byteLength is not an integer within the BIN chunk");
      component = a.at("componentType").get<int>();
      const auto n = json_index(a.at("count"), kMaxAccessorCount + 1);
      if (!n)
        return fail("accessor " + std::to_string(index) + ": count is not an integer in [0, " + std::to_string(kMaxAccessorCount) + "]");
      count = *n;
      const std::string type = a.at("type").get<std::string>();
      width = type == "VEC3" ? 3 : type == "SCALAR" ? 1 : 0;
      const std::size_t size = component == kFloat || component == kUint32 ? 4 : component == kUint16 ? 2 : component == kUint8 ? 1 : 0;
      if (width == 0 || size == 0) return fail("accessor " + std::to_string(index) + ": unsupported type");
      const std::size_t stride = v.value("byteStride", size * static_cast<std::size_t>(width));
      if (stride != size * static_cast<std::size_t>(width))
        return fail("accessor " + std::to_string(index) + ": interleaved views are not supported");
      // Each term is bounded by the buffer before it is added or multiplied, so nothing wraps.
      const auto view_offset = json_index(v.value("byteOffset", json(0)), *buffer_length + 1);
      const auto view_length = json_index(v.at("byteLength"), *buffer_length + 1);
      const auto own_offset = json_index(a.value("byteOffset", json(0)), *buffer_length + 1);
      if (!view_offset || !view_length || !own_offset || *view_offset + *view_length > *buffer_length || *own_offset > *view_length ||
          count > (*view_length - *own_offset) / stride)
        return fail("accessor " + std::to_string(index) + " reaches past its buffer view or the buffer");
      const std::size_t start = *view_offset + *own_offset;
      const std::size_t length = count * stride;
      return bin.substr(start, length);
    };
    for (const json& node : doc.at("nodes")) {
      if (!node.contains("mesh")) continue;
      const auto part = find_part(node.value("name", ""));
      if (!part) continue;
      if (head.find(*part) != nullptr) return fail("part '" + node.value("name", "") + "' appears twice");
      const auto mesh_index = json_index(node.at("mesh"), doc.at("meshes").size());
      if (!mesh_index) return fail("part '" + node.value("name", "") + "': mesh is not an index of a mesh");
      const json& prim = doc.at("meshes").at(*mesh_index).at("primitives").at(0);
      if (prim.value("mode", kTriangles) != kTriangles) return fail("part '" + node.value("name", "") + "': not triangles");
      PartMesh m;
      m.part = *part;
      int comp = 0, width = 0;
      std::size_t count = 0;
      auto pos = accessor_bytes(prim.at("attributes").at("POSITION"), comp, count, width);
      if (!pos) return std::unexpected(pos.error());
      if (comp != kFloat || width != 3) return fail("POSITION must be float32 VEC3");
      m.vertices_mm.resize(static_cast<Eigen::Index>(count), 3);
      for (std::size_t i = 0; i < 3 * count; ++i) {
        float f = 0;
        std::memcpy(&f, pos->data() + 4 * i, 4);
        m.vertices_mm(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = f;
      }
      auto idx = accessor_bytes(prim.at("indices"), comp, count, width);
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
        auto nrm = accessor_bytes(prim.at("attributes").at("NORMAL"), comp, count, width);
        if (!nrm) return std::unexpected(nrm.error());
        if (comp != kFloat || width != 3 || count != static_cast<std::size_t>(m.vertices_mm.rows()))
          return fail("NORMAL must be float32 VEC3, one per vertex");
        for (std::size_t i = 0; i < 3 * count; ++i) {
          float f = 0;
          std::memcpy(&f, nrm->data() + 4 * i, 4);
          m.normals(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = f;
        }
      }
      head.parts.push_back(std::move(m));
    }
    std::sort(head.parts.begin(), head.parts.end(), [](const PartMesh& a, const PartMesh& b) { return a.part < b.part; });
    const json extras =
        doc.contains("scenes") && !doc["scenes"].empty() ? doc["scenes"][0].value("extras", json::object()) : json::object();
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
      const auto v = m == nullptr ? std::nullopt : json_index(l.at("vertex"), static_cast<std::size_t>(m->vertices_mm.rows()));
      if (!v) return fail("landmark vertex is not an integer in range");
      head.landmarks.push_back({*sensor, *part, static_cast<int>(*v)});
    }
  } catch (const json::exception& e) { return fail(std::string("glTF structure: ") + e.what()); } catch (const std::bad_alloc&) {
    return fail("out of memory");
  } catch (const std::exception& e) { return fail(std::string("glTF structure: ") + e.what()); }
  if (head.parts.empty()) return fail("no node is named as a head part");
  return head;
}

}  // namespace fayin::mesh
