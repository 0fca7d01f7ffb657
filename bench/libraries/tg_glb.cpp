#include "tg_glb.hpp"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <limits>
#include <new>
#include <sstream>

#include "mesh/geometry.hpp"
#include "mesh/gltf.hpp"

namespace tg {
namespace {

using namespace fayin::mesh;
using tinygltf::Value;

constexpr int kFloat = 5126, kUint32 = 5125, kUint16 = 5123, kUint8 = 5121;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;
constexpr std::size_t kMaxAccessorCount = std::size_t{1} << 24;

void put(std::vector<unsigned char>& bin, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  bin.insert(bin.end(), b, b + n);
}

int add_vec3(tinygltf::Model& model, std::vector<unsigned char>& bin, const Vertices& m) {
  const std::size_t offset = bin.size();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(m(i, k));
      put(bin, &f, 4);
      lo[k] = std::min(lo[k], static_cast<double>(f));
      hi[k] = std::max(hi[k], static_cast<double>(f));
    }
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bin.size() - offset;
  view.target = kArrayBuffer;
  model.bufferViews.push_back(std::move(view));
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  a.componentType = kFloat;
  a.count = static_cast<std::size_t>(m.rows());
  a.type = TINYGLTF_TYPE_VEC3;
  a.minValues = {lo.x(), lo.y(), lo.z()};
  a.maxValues = {hi.x(), hi.y(), hi.z()};
  model.accessors.push_back(std::move(a));
  return static_cast<int>(model.accessors.size()) - 1;
}

int add_indices(tinygltf::Model& model, std::vector<unsigned char>& bin, const Triangles& t) {
  const std::size_t offset = bin.size();
  std::uint32_t lo = std::numeric_limits<std::uint32_t>::max(), hi = 0;
  for (Eigen::Index f = 0; f < t.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::uint32_t>(t(f, k));
      put(bin, &v, 4);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bin.size() - offset;
  view.target = kElementArrayBuffer;
  model.bufferViews.push_back(std::move(view));
  tinygltf::Accessor a;
  a.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  a.componentType = kUint32;
  a.count = static_cast<std::size_t>(3 * t.rows());
  a.type = TINYGLTF_TYPE_SCALAR;
  a.minValues = {static_cast<double>(lo)};
  a.maxValues = {static_cast<double>(hi)};
  model.accessors.push_back(std::move(a));
  return static_cast<int>(model.accessors.size()) - 1;
}

Eigen::Quaterniond ema_to_gltf() {
  Eigen::Matrix3d r;
  r << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return Eigen::Quaterniond(r);
}

Value vec3_value(const Eigen::Vector3d& v) { return Value(Value::Array{Value(v.x()), Value(v.y()), Value(v.z())}); }

bool refuse_file_exists(const std::string&, void*) { return false; }
std::string keep_path(const std::string& p, void*) { return p; }
bool refuse_read(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
  if (err) *err = "external files are not read";
  return false;
}
bool refuse_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }
// Images are not decoded (today's reader never looks at them either).
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) { return true; }

// A vector of 3 numbers from an extras value, as today's get<std::vector<double>>() (throws on anything else).
std::optional<std::vector<double>> numbers(const Value& v) {
  if (!v.IsArray()) return std::nullopt;
  std::vector<double> out;
  for (std::size_t i = 0; i < v.ArrayLen(); ++i) {
    const Value& e = v.Get(static_cast<int>(i));
    if (!e.IsNumber()) return std::nullopt;
    out.push_back(e.GetNumberAsDouble());
  }
  return out;
}

}  // namespace

std::string write_glb(const Head& head) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "fayin";
  tinygltf::Buffer buffer;
  std::vector<unsigned char>& bin = buffer.data;
  std::vector<int> children;
  for (const PartMesh& m : head.parts) {
    const PartInfo& info = part_infos()[static_cast<std::size_t>(m.part)];
    const int pos = add_vec3(model, bin, m.vertices_mm);
    const Vertices normals = m.normals.rows() == m.vertices_mm.rows() ? m.normals : vertex_normals(m.vertices_mm, m.triangles);
    const int nrm = add_vec3(model, bin, normals);
    const int idx = add_indices(model, bin, m.triangles);
    tinygltf::Material material;
    material.name = std::string(info.name);
    material.pbrMetallicRoughness.baseColorFactor = {info.rgba[0], info.rgba[1], info.rgba[2], info.rgba[3]};
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 0.7;
    if (info.rgba[3] < 1.0f) {
      material.alphaMode = "BLEND";
      material.doubleSided = true;
    }
    model.materials.push_back(std::move(material));
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = pos;
    prim.attributes["NORMAL"] = nrm;
    prim.indices = idx;
    prim.material = static_cast<int>(model.materials.size()) - 1;
    prim.mode = kTriangles;
    tinygltf::Mesh mesh;
    mesh.name = std::string(info.name);
    mesh.primitives.push_back(std::move(prim));
    model.meshes.push_back(std::move(mesh));
    tinygltf::Node node;
    node.name = std::string(info.name);
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    model.nodes.push_back(std::move(node));
    children.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  const Eigen::Quaterniond q = ema_to_gltf();
  tinygltf::Node root;
  root.name = "head";
  root.children = children;
  root.rotation = {q.x(), q.y(), q.z(), q.w()};
  root.scale = {0.001, 0.001, 0.001};
  model.nodes.push_back(std::move(root));
  Value::Array landmarks;
  for (const Landmark& l : head.landmarks)
    landmarks.push_back(
        Value(Value::Object{{"sensor", Value(std::string(fayin::synth::articulatory_sensors()[static_cast<std::size_t>(l.sensor)].role))},
                            {"part", Value(std::string(part_infos()[static_cast<std::size_t>(l.part)].name))},
                            {"vertex", Value(l.vertex)}}));
  tinygltf::Scene scene;
  scene.name = head.name;
  scene.nodes = {static_cast<int>(model.nodes.size()) - 1};
  scene.extras =
      Value(Value::Object{{"fayin_head", Value(head.name)},
                          {"units", Value(std::string("mm"))},
                          {"frame", Value(std::string("EMA head frame: x anterior, y left, z up, origin at the upper incisor edge"))},
                          {"landmarks", Value(std::move(landmarks))},
                          {"jaw_hinge_mm", vec3_value(head.jaw_hinge_mm)},
                          {"jaw_axis", vec3_value(head.jaw_axis)}});
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
  while (bin.size() % 4 != 0) bin.push_back(0);
  model.buffers.push_back(std::move(buffer));
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  writer.WriteGltfSceneToStream(&model, out, false, true);
  return std::move(out).str();
}

std::expected<Head, MeshError> read_glb(std::string_view bytes, std::string_view source) {
  auto fail = [&](const std::string& what) { return std::unexpected(MeshError{"mesh: " + std::string(source) + ": " + what}); };
  if (bytes.size() > kMaxGlbBytes) return fail("larger than 1 GiB");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{refuse_file_exists, keep_path, refuse_read, refuse_write, nullptr});
  tinygltf::Model model;
  std::string err, warn;
  try {
    if (!loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                     static_cast<unsigned int>(bytes.size())))
      return fail(err.empty() ? std::string("tinygltf refused the file") : err);
  } catch (const std::bad_alloc&) { return fail("out of memory"); } catch (const std::exception& e) {
    return fail(std::string("tinygltf threw: ") + e.what());
  }
  if (!model.buffers.empty() && !model.buffers[0].uri.empty()) return fail("only buffer 0 (the BIN chunk) is supported");
  const std::vector<unsigned char> no_bytes;
  const std::vector<unsigned char>& bin = model.buffers.empty() ? no_bytes : model.buffers[0].data;

  auto accessor_bytes = [&](int ref, int& component, std::size_t& count, int& width) -> std::expected<const unsigned char*, MeshError> {
    if (ref < 0 || static_cast<std::size_t>(ref) >= model.accessors.size())
      return fail("an accessor reference is not an index of an accessor");
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(ref)];
    if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size())
      return fail("accessor " + std::to_string(ref) + ": bufferView is not an index of a buffer view");
    const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (v.buffer != 0 || model.buffers.empty()) return fail("only buffer 0 (the BIN chunk) is supported");
    component = a.componentType;
    if (a.count > kMaxAccessorCount)
      return fail("accessor " + std::to_string(ref) + ": count is not an integer in [0, " + std::to_string(kMaxAccessorCount) + "]");
    count = a.count;
    width = a.type == TINYGLTF_TYPE_VEC3 ? 3 : a.type == TINYGLTF_TYPE_SCALAR ? 1 : 0;
    const std::size_t size = component == kFloat || component == kUint32 ? 4 : component == kUint16 ? 2 : component == kUint8 ? 1 : 0;
    if (width == 0 || size == 0) return fail("accessor " + std::to_string(ref) + ": unsupported type");
    const std::size_t stride = v.byteStride != 0 ? v.byteStride : size * static_cast<std::size_t>(width);
    if (stride != size * static_cast<std::size_t>(width))
      return fail("accessor " + std::to_string(ref) + ": interleaved views are not supported");
    if (v.byteOffset > bin.size() || v.byteLength > bin.size() || a.byteOffset > bin.size() || v.byteOffset + v.byteLength > bin.size() ||
        a.byteOffset > v.byteLength || count > (v.byteLength - a.byteOffset) / stride)
      return fail("accessor " + std::to_string(ref) + " reaches past its buffer view or the buffer");
    return bin.data() + v.byteOffset + a.byteOffset;
  };

  Head head;
  for (const tinygltf::Node& node : model.nodes) {
    if (node.mesh < 0) continue;
    const auto part = find_part(node.name);
    if (!part) continue;
    if (head.find(*part) != nullptr) return fail("part '" + node.name + "' appears twice");
    if (static_cast<std::size_t>(node.mesh) >= model.meshes.size()) return fail("part '" + node.name + "': mesh is not an index of a mesh");
    const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
    if (mesh.primitives.empty()) return fail("part '" + node.name + "': no primitive");
    const tinygltf::Primitive& prim = mesh.primitives[0];
    if (prim.mode != kTriangles) return fail("part '" + node.name + "': not triangles");
    PartMesh m;
    m.part = *part;
    int comp = 0, width = 0;
    std::size_t count = 0;
    const auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end()) return fail("part '" + node.name + "': no POSITION");
    auto pos = accessor_bytes(position->second, comp, count, width);
    if (!pos) return std::unexpected(pos.error());
    if (comp != kFloat || width != 3) return fail("POSITION must be float32 VEC3");
    m.vertices_mm.resize(static_cast<Eigen::Index>(count), 3);
    for (std::size_t i = 0; i < 3 * count; ++i) {
      float f = 0;
      std::memcpy(&f, *pos + 4 * i, 4);
      m.vertices_mm(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = f;
    }
    if (prim.indices < 0) return fail("part '" + node.name + "': no indices");
    auto idx = accessor_bytes(prim.indices, comp, count, width);
    if (!idx) return std::unexpected(idx.error());
    if (width != 1 || count % 3 != 0 || comp == kFloat) return fail("indices must be unsigned integer scalars, 3 per triangle");
    m.triangles.resize(static_cast<Eigen::Index>(count / 3), 3);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint32_t v = 0;
      if (comp == kUint32) std::memcpy(&v, *idx + 4 * i, 4);
      if (comp == kUint16) {
        std::uint16_t s = 0;
        std::memcpy(&s, *idx + 2 * i, 2);
        v = s;
      }
      if (comp == kUint8) v = (*idx)[i];
      if (v >= static_cast<std::uint32_t>(m.vertices_mm.rows())) return fail("index " + std::to_string(v) + " out of range");
      m.triangles(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = static_cast<int>(v);
    }
    update_normals(m);
    if (const auto normal = prim.attributes.find("NORMAL"); normal != prim.attributes.end()) {
      auto nrm = accessor_bytes(normal->second, comp, count, width);
      if (!nrm) return std::unexpected(nrm.error());
      if (comp != kFloat || width != 3 || count != static_cast<std::size_t>(m.vertices_mm.rows()))
        return fail("NORMAL must be float32 VEC3, one per vertex");
      for (std::size_t i = 0; i < 3 * count; ++i) {
        float f = 0;
        std::memcpy(&f, *nrm + 4 * i, 4);
        m.normals(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = f;
      }
    }
    head.parts.push_back(std::move(m));
  }
  std::sort(head.parts.begin(), head.parts.end(), [](const PartMesh& a, const PartMesh& b) { return a.part < b.part; });
  const Value extras = model.scenes.empty() ? Value(Value::Object{}) : model.scenes[0].extras;
  if (extras.Type() != tinygltf::NULL_TYPE && !extras.IsObject()) return fail("glTF structure: scene extras are not an object");
  head.name = std::string(source);
  if (extras.Has("fayin_head")) {
    if (!extras.Get("fayin_head").IsString()) return fail("glTF structure: fayin_head is not a string");
    head.name = extras.Get("fayin_head").Get<std::string>();
  }
  if (extras.Has("jaw_hinge_mm")) {
    const auto h = numbers(extras.Get("jaw_hinge_mm"));
    if (!h) return fail("glTF structure: jaw_hinge_mm is not an array of numbers");
    if (h->size() == 3) head.jaw_hinge_mm = Eigen::Vector3d((*h)[0], (*h)[1], (*h)[2]);
  }
  if (extras.Has("jaw_axis")) {
    const auto a = numbers(extras.Get("jaw_axis"));
    if (!a) return fail("glTF structure: jaw_axis is not an array of numbers");
    if (a->size() == 3) head.jaw_axis = Eigen::Vector3d((*a)[0], (*a)[1], (*a)[2]);
  }
  if (extras.Has("landmarks")) {
    const Value& landmarks = extras.Get("landmarks");
    if (!landmarks.IsArray()) return fail("glTF structure: landmarks is not an array");
    for (std::size_t i = 0; i < landmarks.ArrayLen(); ++i) {
      const Value& l = landmarks.Get(static_cast<int>(i));
      if (!l.IsObject() || !l.Get("sensor").IsString() || !l.Get("part").IsString())
        return fail("glTF structure: a landmark is not {sensor, part, vertex}");
      const auto sensor = fayin::synth::find_sensor(l.Get("sensor").Get<std::string>());
      const auto part = find_part(l.Get("part").Get<std::string>());
      if (!sensor || !part) return fail("landmark names an unknown sensor or part");
      const PartMesh* m = head.find(*part);
      const Value& v = l.Get("vertex");
      if (m == nullptr || !v.IsInt() || v.Get<int>() < 0 || v.Get<int>() >= m->vertices_mm.rows())
        return fail("landmark vertex is not an integer in range");
      head.landmarks.push_back({*sensor, *part, v.Get<int>()});
    }
  }
  if (head.parts.empty()) return fail("no node is named as a head part");
  return head;
}

}  // namespace tg
