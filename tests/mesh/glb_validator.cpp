#include "mesh/glb_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>

namespace fayin::testing {
namespace {

std::uint32_t u32(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::size_t component_size(int type) {
  switch (type) {
    case 5120:
    case 5121: return 1;
    case 5122:
    case 5123: return 2;
    case 5125:
    case 5126: return 4;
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

float f32(std::string_view s, std::size_t at) {
  float v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

// The bytes of a float32 accessor with width components, or empty when it does not fit (already reported).
std::vector<float> floats_of(const nlohmann::json& a, const nlohmann::json& views, std::string_view bin, std::size_t width) {
  if (a.value("componentType", 0) != 5126 || !a.contains("bufferView")) return {};
  const std::size_t view = a["bufferView"].get<std::size_t>();
  if (view >= views.size()) return {};
  const std::size_t stride = views[view].value("byteStride", 4 * width);
  const std::size_t count = a.value("count", std::size_t{0});
  const std::size_t off = views[view].value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
  if (count == 0 || off + (count - 1) * stride + 4 * width > bin.size()) return {};
  std::vector<float> out;
  out.reserve(count * width);
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t k = 0; k < width; ++k) out.push_back(f32(bin, off + i * stride + 4 * k));
  return out;
}

// min/max present, finite, and equal to the data's per-component extremes (the glTF spec requires exact
// bounds for POSITION and animation inputs).
void check_bounds(const std::string& what, const nlohmann::json& a, const std::vector<float>& data, std::size_t width,
                  const std::function<void(std::string)>& problem) {
  if (!a.contains("min") || !a.contains("max") || a["min"].size() != width || a["max"].size() != width) {
    problem(what + ": min/max missing or of the wrong width");
    return;
  }
  for (std::size_t k = 0; k < width; ++k) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    bool finite = true;
    for (std::size_t i = k; i < data.size(); i += width) {
      finite = finite && std::isfinite(data[i]);
      lo = std::min(lo, data[i]);
      hi = std::max(hi, data[i]);
    }
    if (!finite) problem(what + ": non-finite data");
    const double mn = a["min"][k].get<double>(), mx = a["max"][k].get<double>();
    if (!std::isfinite(mn) || !std::isfinite(mx)) problem(what + ": non-finite min/max");
    if (static_cast<float>(mn) != lo || static_cast<float>(mx) != hi) problem(what + ": min/max differ from the data");
  }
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
      } catch (const std::exception& e) { problem(std::string("JSON chunk does not parse: ") + e.what()); }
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
      if (!pos.contains("min") || !pos.contains("max"))
        problem("POSITION accessor without min/max");
      else
        check_bounds("POSITION accessor " + attr["POSITION"].dump(), pos, floats_of(pos, views, r.bin, 3), 3, problem);
      const std::size_t vertices = pos.value("count", std::size_t{0});
      const auto targets = p.value("targets", nlohmann::json::array());
      for (std::size_t t = 0; t < targets.size(); ++t) {
        if (!targets[t].contains("POSITION")) continue;
        const std::size_t ti = targets[t]["POSITION"].get<std::size_t>();
        if (ti >= accessors.size()) {
          problem("morph target " + std::to_string(t) + " names no accessor");
          continue;
        }
        const auto& ta = accessors[ti];
        if (ta.value("count", std::size_t{0}) != vertices) problem("morph target " + std::to_string(t) + " count != POSITION count");
        check_bounds("morph target " + std::to_string(t) + " POSITION", ta, floats_of(ta, views, r.bin, 3), 3, problem);
      }
      if (m.contains("weights") && m["weights"].size() != targets.size()) problem("mesh weights length != morph target count");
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
  // Animations: each channel's sampler reads times (float SCALAR, min/max exact, non-decreasing) and, for a
  // weights channel, targets values per key (3 x targets for CUBICSPLINE).
  const auto nodes = j.value("nodes", nlohmann::json::array());
  const auto meshes = j.value("meshes", nlohmann::json::array());
  const auto animations = j.value("animations", nlohmann::json::array());
  for (std::size_t ai = 0; ai < animations.size(); ++ai) {
    const auto& anim = animations[ai];
    const std::string an = "animation " + std::to_string(ai);
    const auto samplers = anim.value("samplers", nlohmann::json::array());
    for (const auto& c : anim.value("channels", nlohmann::json::array())) {
      const std::size_t si = c.value("sampler", std::size_t{1} << 30);
      if (si >= samplers.size()) {
        problem(an + ": channel names no sampler");
        continue;
      }
      const auto& s = samplers[si];
      const std::size_t in = s.value("input", std::size_t{1} << 30), out = s.value("output", std::size_t{1} << 30);
      if (in >= accessors.size() || out >= accessors.size()) {
        problem(an + ": sampler names no accessor");
        continue;
      }
      const auto& ia = accessors[in];
      if (ia.value("type", "") != "SCALAR" || ia.value("componentType", 0) != 5126) problem(an + ": sampler input is not float SCALAR");
      const std::vector<float> times = floats_of(ia, views, r.bin, 1);
      check_bounds(an + " sampler input", ia, times, 1, problem);
      for (std::size_t k = 1; k < times.size(); ++k)
        if (!(times[k] > times[k - 1])) {
          problem(an + ": sampler input times not strictly increasing");
          break;
        }
      const std::string interpolation = s.value("interpolation", "LINEAR");
      if (interpolation != "LINEAR" && interpolation != "STEP" && interpolation != "CUBICSPLINE") problem(an + ": unknown interpolation");
      const auto target = c.value("target", nlohmann::json::object());
      if (target.value("path", "") != "weights") continue;
      const std::size_t node = target.value("node", std::size_t{1} << 30);
      if (node >= nodes.size() || !nodes[node].contains("mesh") || nodes[node]["mesh"].get<std::size_t>() >= meshes.size()) {
        problem(an + ": weights channel targets no node with a mesh");
        continue;
      }
      const auto& mesh = meshes[nodes[node]["mesh"].get<std::size_t>()];
      std::size_t n_targets = 0;
      for (const auto& p : mesh.value("primitives", nlohmann::json::array())) {
        const std::size_t t = p.value("targets", nlohmann::json::array()).size();
        if (n_targets != 0 && t != n_targets) problem(an + ": primitives of one mesh disagree on the morph target count");
        n_targets = std::max(n_targets, t);
      }
      if (n_targets == 0) {
        problem(an + ": weights channel on a mesh without morph targets");
        continue;
      }
      const auto& oa = accessors[out];
      if (oa.value("type", "") != "SCALAR") problem(an + ": weights output is not SCALAR");
      const std::size_t per_key = (interpolation == "CUBICSPLINE" ? 3 : 1) * n_targets;
      if (oa.value("count", std::size_t{0}) != ia.value("count", std::size_t{0}) * per_key)
        problem(an + ": weights output count != input count x morph targets");
    }
  }
  return r;
}

}  // namespace fayin::testing
