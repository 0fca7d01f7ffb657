#include "deform/test_heads.hpp"

#include <map>
#include <utility>
#include <vector>

namespace fayin::deform::testing {
namespace {

using Eigen::Vector3d;
using mesh::Part;

void finish(mesh::PartMesh& m, const std::vector<Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  m.vertices_mm.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.vertices_mm.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.triangles.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  m.normals = m.vertices_mm.rowwise().normalized();
}

// A sheet z = height(x, y) over a grid (the palate's lower surface), n by n vertices.
template <typename F>
mesh::PartMesh sheet(Part part, Vector3d lo, Vector3d hi, int n, F height) {
  mesh::PartMesh m;
  m.part = part;
  std::vector<Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = lo.x() + (hi.x() - lo.x()) * i / (n - 1);
      const double y = lo.y() + (hi.y() - lo.y()) * j / (n - 1);
      v.emplace_back(x, y, height(x, y));
    }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j;
      f.emplace_back(a, a + n, a + 1);
      f.emplace_back(a + 1, a + n, a + n + 1);
    }
  finish(m, v, f);
  return m;
}

void glue(mesh::Head& head, synth::Sensor s, Part part, const synth::Pose& rest_mm) {
  for (mesh::PartMesh& m : head.parts) {
    if (m.part != part) continue;
    const Eigen::RowVector3d target = rest_mm.row(static_cast<int>(s));
    Eigen::Index best = 0;
    (m.vertices_mm.rowwise() - target).rowwise().squaredNorm().minCoeff(&best);
    m.vertices_mm.row(best) = target;
    head.landmarks.push_back({s, part, static_cast<int>(best)});
  }
}

}  // namespace

mesh::PartMesh ellipsoid(Part part, const Vector3d& centre, const Vector3d& radii, int level) {
  std::vector<Vector3d> v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Eigen::Vector3i> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const Eigen::Vector3i& t : f) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.insert(next.end(), {{t[0], ab, ca}, {ab, t[1], bc}, {ca, bc, t[2]}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  for (Vector3d& p : v) p = centre + p.cwiseProduct(radii);
  mesh::PartMesh m;
  m.part = part;
  finish(m, v, f);
  return m;
}

mesh::Head ellipsoid_head(const synth::Pose& rest_mm) {
  mesh::Head h;
  h.name = "ellipsoids";
  h.parts.push_back(ellipsoid(Part::face, {-45, 0, -10}, {70, 75, 110}, 4));
  h.parts.push_back(ellipsoid(Part::upper_lip, {8, 0, 4}, {5, 25, 4}, 3));
  h.parts.push_back(ellipsoid(Part::lower_lip, {7, 0, -7}, {5, 24, 4}, 3));
  h.parts.push_back(ellipsoid(Part::upper_teeth, {-4, 0, 5}, {4, 18, 5}, 3));
  h.parts.push_back(ellipsoid(Part::lower_teeth, {-5, 0, -6}, {4, 17, 5}, 3));
  h.parts.push_back(ellipsoid(Part::jaw, {-35, 0, -25}, {35, 40, 8}, 3));
  h.parts.push_back(ellipsoid(Part::tongue, {-30, 0, -9}, {22, 16, 9}, 4));
  // A vault whose lower surface is 8 mm above the midline at rest and lower to the sides: low enough that
  // high tongue targets (i, zh) reach it.
  h.parts.push_back(sheet(Part::hard_palate, {-48, -22, 0}, {-6, 22, 0}, 33,
                          [](double, double y) { return 3.0 + 5.0 * (1.0 - (y / 22.0) * (y / 22.0)); }));
  h.parts.push_back(ellipsoid(Part::velum, {-56, 0, 2}, {8, 10, 3}, 3));
  glue(h, synth::Sensor::tongue_tip, Part::tongue, rest_mm);
  glue(h, synth::Sensor::tongue_body, Part::tongue, rest_mm);
  glue(h, synth::Sensor::tongue_root, Part::tongue, rest_mm);
  glue(h, synth::Sensor::upper_lip, Part::upper_lip, rest_mm);
  glue(h, synth::Sensor::lower_lip, Part::lower_lip, rest_mm);
  glue(h, synth::Sensor::right_lip_corner, Part::upper_lip, rest_mm);
  glue(h, synth::Sensor::left_lip_corner, Part::upper_lip, rest_mm);
  h.jaw_hinge_mm = {-75, 0, 25};
  h.jaw_axis = Vector3d::UnitY();
  return h;
}

}  // namespace fayin::deform::testing
