#include "mesh/glb_validator.hpp"

#include <cstdint>
#include <cstring>

namespace fayin::testing {
namespace {

std::uint32_t u32(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::size_t component_size(int type) {
  switch (type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: return 0;
  }
}

std::size_t type_width(const std::string& t) {
  if (t == "SCALAR") return 1;
  if (t == "VEC2") return 2;
  if (t == "VEC3") return 3;
  if (t == "VEC4") return 4;
  if (t == "MAT4") return 16;
  return 0;
}

}  // namespace

GlbReport validate_glb(std::string_view b) {
  GlbReport r;
  auto problem = [&](std::string p) { r.problems.push_back(std::move(p)); };
  if (b.size() < 28) {
    problem("shorter than a header and one chunk");
    return r;
  }
  if (u32(b, 0) != 0x46546C67) problem("magic is not glTF");
  if (u32(b, 4) != 2) problem("version is not 2");
  if (u32(b, 8) != b.size()) problem("length field != file size");
  std::size_t at = 12;
  int chunk = 0;
  while (at < b.size()) {
    if (at + 8 > b.size()) {
      problem("truncated chunk header");
      break;
    }
    const std::uint32_t len = u32(b, at), type = u32(b, at + 4);
    if (len % 4 != 0) problem("chunk " + std::to_string(chunk) + " length not 4-byte aligned");
    if (at + 8 + len > b.size()) {
      problem("chunk " + std::to_string(chunk) + " runs past the file");
      break;
    }
    const std::string_view data = b.substr(at + 8, len);
    if (chunk == 0) {
      if (type != 0x4E4F534A) problem("first chunk is not JSON");
      try {
        r.json = nlohmann::json::parse(data);
      } catch (const std::exception& e) {
        problem(std::string("JSON chunk does not parse: ") + e.what());
      }
    } else if (chunk == 1) {
      if (type != 0x004E4942) problem("second chunk is not BIN");
      r.bin = data;
    }
    at += 8 + len;
    ++chunk;
  }
  const auto& j = r.json;
  if (!j.is_object()) return r;
  if (j.value("asset", nlohmann::json::object()).value("version", "") != "2.0") problem("asset.version is not 2.0");
  const auto buffers = j.value("buffers", nlohmann::json::array());
  if (buffers.size() != 1 || buffers[0].value("byteLength", std::size_t{0}) > r.bin.size()) problem("buffer 0 larger than the BIN chunk");
  const auto views = j.value("bufferViews", nlohmann::json::array());
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& v = views[i];
    if (v.value("byteOffset", std::size_t{0}) + v.value("byteLength", std::size_t{0}) > buffers[0].value("byteLength", std::size_t{0}))
      problem("bufferView " + std::to_string(i) + " outside its buffer");
    if (v.value("byteOffset", std::size_t{0}) % 4 != 0) problem("bufferView " + std::to_string(i) + " not 4-byte aligned");
  }
  const auto accessors = j.value("accessors", nlohmann::json::array());
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const auto& a = accessors[i];
    const std::size_t view = a.value("bufferView", std::size_t{1} << 30);
    if (view >= views.size()) {
      problem("accessor " + std::to_string(i) + " names no bufferView");
      continue;
    }
    const std::size_t elem = component_size(a.value("componentType", 0)) * type_width(a.value("type", ""));
    if (elem == 0) problem("accessor " + std::to_string(i) + " has a bad type");
    const std::size_t stride = views[view].value("byteStride", elem);
    const std::size_t count = a.value("count", std::size_t{0});
    const std::size_t end = a.value("byteOffset", std::size_t{0}) + (count == 0 ? 0 : (count - 1) * stride + elem);
    if (end > views[view].value("byteLength", std::size_t{0})) problem("accessor " + std::to_string(i) + " reaches past its bufferView");
  }
  for (const auto& m : j.value("meshes", nlohmann::json::array()))
    for (const auto& p : m.value("primitives", nlohmann::json::array())) {
      const auto& attr = p.value("attributes", nlohmann::json::object());
      if (!attr.contains("POSITION")) {
        problem("primitive without POSITION");
        continue;
      }
      const auto& pos = accessors.at(attr["POSITION"].get<std::size_t>());
      if (!pos.contains("min") || !pos.contains("max")) problem("POSITION accessor without min/max");
      const std::size_t vertices = pos.value("count", std::size_t{0});
      if (attr.contains("NORMAL") && accessors.at(attr["NORMAL"].get<std::size_t>()).value("count", std::size_t{0}) != vertices)
        problem("NORMAL count != POSITION count");
      if (p.contains("indices")) {
        const auto& idx = accessors.at(p["indices"].get<std::size_t>());
        if (!idx.contains("max") || idx["max"][0].get<std::size_t>() >= vertices) problem("index max >= vertex count");
        // Check the actual index data too.
        const auto& v = views.at(idx["bufferView"].get<std::size_t>());
        const std::size_t off = v.value("byteOffset", std::size_t{0}) + idx.value("byteOffset", std::size_t{0});
        for (std::size_t k = 0; k < idx.value("count", std::size_t{0}) && idx.value("componentType", 0) == 5125; ++k)
          if (off + 4 * k + 4 <= r.bin.size() && u32(r.bin, off + 4 * k) >= vertices) {
            problem("an index >= vertex count");
            break;
          }
      }
      if (p.contains("material") && p["material"].get<std::size_t>() >= j.value("materials", nlohmann::json::array()).size())
        problem("primitive names no material");
    }
  return r;
}

}  // namespace fayin::testing
