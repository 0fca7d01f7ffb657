#include "mesh/manifest.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mesh/default_head.hpp"
#include "mesh/geometry.hpp"
#include "mesh/gltf.hpp"
#include "mesh/json_parse.hpp"
#include "mesh/landmarks.hpp"
#include "mesh/obj.hpp"

namespace fayin::mesh {
namespace {

using nlohmann::json;

// A manifest is a page of JSON; refusing larger ones bounds what a hostile file can make us parse.
constexpr std::uintmax_t kMaxManifestBytes = 1 << 20;
// Points whose second singular value (of the centred cloud) is below this fraction of the first lie on a
// line (or a point); a similarity fitted to them leaves the rotation about that line undetermined.
constexpr double kMinPlanarity = 1e-6;

bool spans_a_plane(const Eigen::Matrix3Xd& p) {
  const Eigen::Matrix3Xd c = p.colwise() - p.rowwise().mean();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3Xd>(c).singularValues();
  return s[0] > 0.0 && s[1] > kMinPlanarity * s[0];
}

}  // namespace

std::expected<LoadedHead, MeshError> load_head_manifest(const std::filesystem::path& manifest_path, const std::filesystem::path& asset_dir,
                                                        const synth::Pose& rest_mm) {
  const std::string src = manifest_path.string();
  std::error_code ec;
  const auto size = std::filesystem::file_size(manifest_path, ec);
  if (ec) return std::unexpected(MeshError{"mesh: " + src + ": cannot open"});
  if (size > kMaxManifestBytes) return std::unexpected(MeshError{"mesh: " + src + ": larger than 1 MiB"});
  std::ifstream in(manifest_path, std::ios::binary);
  if (!in) return std::unexpected(MeshError{"mesh: " + src + ": cannot open"});
  std::stringstream text;
  text << in.rdbuf();
  return load_head_manifest_text(text.str(), src, asset_dir, rest_mm);
}

std::expected<LoadedHead, MeshError> load_head_manifest_text(std::string_view text, std::string_view source,
                                                             const std::filesystem::path& asset_dir, const synth::Pose& rest_mm) {
  const std::string src(source);
  auto fail = [&](const std::string& what) { return std::unexpected(MeshError{"mesh: " + src + ": " + what}); };
  if (text.size() > kMaxManifestBytes) return fail("larger than 1 MiB");
  auto parsed = parse_json_bounded(text);
  if (!parsed) return fail("not JSON: " + parsed.error());
  const json doc = std::move(*parsed);
  LoadedHead out;
  Head& head = out.head;
  std::vector<Part> omit;
  try {
    head.name = doc.value("name", src);
    // Parts from files, in file units.
    std::map<std::string, ObjMesh> objs;
    for (const json& p : doc.at("parts")) {
      const std::string name = p.at("part").get<std::string>();
      const auto part = find_part(name);
      if (!part) return fail("unknown part '" + name + "'");
      if (head.find(*part) != nullptr) return fail("part '" + name + "' given twice");
      const std::filesystem::path file = asset_dir / p.at("file").get<std::string>();
      if (file.extension() == ".glb") {
        std::error_code size_ec;
        const auto glb_size = std::filesystem::file_size(file, size_ec);
        if (size_ec) return fail(file.string() + ": cannot open");
        if (glb_size > kMaxGlbBytes) return fail(file.string() + ": larger than 1 GiB");
        std::ifstream g(file, std::ios::binary);
        if (!g) return fail(file.string() + ": cannot open");
        std::stringstream ss;
        ss << g.rdbuf();
        auto glb = read_glb(ss.str(), file.string());
        if (!glb) return std::unexpected(glb.error());
        const PartMesh* m = glb->find(*part);
        if (m == nullptr) return fail(file.string() + ": has no part '" + name + "'");
        head.parts.push_back(*m);
        continue;
      }
      auto it = objs.find(file.string());
      if (it == objs.end()) {
        auto obj = read_obj_file(file);
        if (!obj) return std::unexpected(obj.error());
        it = objs.emplace(file.string(), std::move(*obj)).first;
      }
      auto m = obj_part(it->second, *part, p.value("group", ""), file.string());
      if (!m) return std::unexpected(m.error());
      if (p.value("flip", false)) flip_triangles(m->triangles);
      update_normals(*m);
      head.parts.push_back(std::move(*m));
    }
    for (const json& o : doc.value("omit", json::array())) {
      const auto part = find_part(o.get<std::string>());
      if (!part) return fail("omit: unknown part '" + o.get<std::string>() + "'");
      omit.push_back(*part);
    }
    auto part_mesh = [&](const std::string& name) -> const PartMesh* {
      const auto part = find_part(name);
      return part ? head.find(*part) : nullptr;
    };
    // A vertex reference: {"part", "vertex"} or {"part", "near": [x, y, z] in file units}.
    auto vertex_of = [&](const json& j, Part& part, int& vertex) -> std::optional<std::string> {
      const std::string name = j.at("part").get<std::string>();
      const PartMesh* m = part_mesh(name);
      if (m == nullptr) return "references part '" + name + "', which the manifest does not load";
      part = m->part;
      if (j.contains("vertex")) {
        const json& jv = j.at("vertex");
        if (!jv.is_number_integer()) return "vertex of '" + name + "' is not an integer";
        const auto v = jv.get<std::int64_t>();
        if (v < 0 || v >= m->vertices_mm.rows()) return "vertex " + std::to_string(v) + " out of range for '" + name + "'";
        vertex = static_cast<int>(v);
        return std::nullopt;
      }
      const auto near = j.at("near").get<std::vector<double>>();
      if (near.size() != 3) return "'near' needs 3 coordinates";
      vertex = nearest_vertex(m->vertices_mm, Eigen::Vector3d(near[0], near[1], near[2]));
      return std::nullopt;
    };
    std::vector<Landmark> landmarks;
    for (const json& l : doc.at("landmarks")) {
      const auto sensor = synth::find_sensor(l.at("sensor").get<std::string>());
      if (!sensor) return fail("landmarks: unknown sensor '" + l.at("sensor").get<std::string>() + "'");
      Landmark lm{*sensor, Part::face, 0};
      if (auto e = vertex_of(l, lm.part, lm.vertex)) return fail("landmark " + l.at("sensor").get<std::string>() + ": " + *e);
      landmarks.push_back(lm);
    }
    // Registration pairs: {"sensor": s} (its landmark onto its rest position) or a vertex reference with
    // "target_mm".
    std::vector<Eigen::Vector3d> from, to;
    for (const json& r : doc.at("registration").at("pairs")) {
      if (r.contains("sensor")) {
        const auto sensor = synth::find_sensor(r.at("sensor").get<std::string>());
        if (!sensor) return fail("registration: unknown sensor '" + r.at("sensor").get<std::string>() + "'");
        const auto it = std::find_if(landmarks.begin(), landmarks.end(), [&](const Landmark& l) { return l.sensor == *sensor; });
        if (it == landmarks.end()) return fail("registration: sensor '" + r.at("sensor").get<std::string>() + "' has no landmark");
        from.emplace_back(head.find(it->part)->vertices_mm.row(it->vertex).transpose());
        to.emplace_back(rest_mm.row(static_cast<int>(*sensor)).transpose());
        continue;
      }
      Part part = Part::face;
      int vertex = 0;
      if (auto e = vertex_of(r, part, vertex)) return fail("registration: " + *e);
      const auto target = r.at("target_mm").get<std::vector<double>>();
      if (target.size() != 3) return fail("registration: 'target_mm' needs 3 coordinates");
      from.emplace_back(head.find(part)->vertices_mm.row(vertex).transpose());
      to.emplace_back(target[0], target[1], target[2]);
    }
    if (from.size() < 4) return fail("registration needs at least 4 pairs, has " + std::to_string(from.size()));
    Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(from.size())), b(3, static_cast<Eigen::Index>(from.size()));
    for (std::size_t i = 0; i < from.size(); ++i) {
      a.col(static_cast<Eigen::Index>(i)) = from[i];
      b.col(static_cast<Eigen::Index>(i)) = to[i];
    }
    if (!a.allFinite() || !b.allFinite()) return fail("registration: a pair is not finite");
    if (!spans_a_plane(a)) return fail("registration: the pairs' source points are coincident or collinear");
    if (!spans_a_plane(b)) return fail("registration: the pairs' targets are coincident or collinear");
    const Eigen::Matrix4d t = Eigen::umeyama(a, b, true);
    const Eigen::Matrix3d sr = t.topLeftCorner<3, 3>();
    const double scale = std::cbrt(sr.determinant());
    if (!std::isfinite(scale) || !(scale > 0.0) || !t.allFinite())
      return fail("registration: the fitted scale is not finite and > 0 (" + std::to_string(scale) + ")");
    const Eigen::Matrix3d rot = sr / scale;
    const Eigen::Vector3d shift = t.topRightCorner<3, 1>();
    double sum2 = 0.0;
    for (Eigen::Index i = 0; i < a.cols(); ++i) {
      const double r = (sr * a.col(i) + shift - b.col(i)).norm();
      sum2 += r * r;
      out.registration_max_mm = std::max(out.registration_max_mm, r);
    }
    out.registration_pairs = static_cast<int>(a.cols());
    out.registration_scale = scale;
    out.registration_rms_mm = std::sqrt(sum2 / static_cast<double>(a.cols()));
    for (PartMesh& m : head.parts) transform(m, scale, rot, shift);
    // Landmarks: measured, then pinned onto the rest pose so the sensors drive their vertices exactly.
    out.landmark_error_mm.fill(-1.0);
    const double pin_radius = doc.value("pin_radius_mm", kLandmarkPinRadiusMm);
    for (PartMesh& m : head.parts) {
      std::vector<int> vertices;
      std::vector<Eigen::Vector3d> targets;
      for (const Landmark& l : landmarks) {
        if (l.part != m.part) continue;
        const Eigen::Vector3d target = rest_mm.row(static_cast<int>(l.sensor)).transpose();
        out.landmark_error_mm[static_cast<std::size_t>(l.sensor)] = (Eigen::Vector3d(m.vertices_mm.row(l.vertex)) - target).norm();
        vertices.push_back(l.vertex);
        targets.push_back(target);
      }
      pin_vertices(m, vertices, targets, pin_radius);
    }
    head.landmarks = landmarks;
  } catch (const json::exception& e) { return fail(std::string("manifest structure: ") + e.what()); } catch (const std::exception& e) {
    return fail(std::string("manifest: ") + e.what());
  }
  // The rest from the procedural head.
  const Head procedural = default_head(rest_mm);
  head.jaw_hinge_mm = procedural.jaw_hinge_mm;
  head.jaw_axis = procedural.jaw_axis;
  for (const PartMesh& p : procedural.parts) {
    if (head.find(p.part) != nullptr || std::find(omit.begin(), omit.end(), p.part) != omit.end()) continue;
    head.parts.push_back(p);
    out.procedural_parts.push_back(p.part);
  }
  std::sort(head.parts.begin(), head.parts.end(), [](const PartMesh& x, const PartMesh& y) { return x.part < y.part; });
  return out;
}

}  // namespace fayin::mesh
