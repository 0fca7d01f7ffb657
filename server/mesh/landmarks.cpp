#include "mesh/landmarks.hpp"

#include <Eigen/LU>
#include <algorithm>

#include "mesh/geometry.hpp"

namespace fayin::mesh {

Part default_part_of(synth::Sensor s) {
  switch (s) {
    case synth::Sensor::tongue_tip:
    case synth::Sensor::tongue_body:
    case synth::Sensor::tongue_root: return Part::tongue;
    case synth::Sensor::lower_lip: return Part::lower_lip;
    case synth::Sensor::upper_lip:
    case synth::Sensor::right_lip_corner:
    case synth::Sensor::left_lip_corner: return Part::upper_lip;
  }
  return Part::tongue;
}

namespace {

double falloff(double d2, double r2) {
  if (d2 >= r2) return 0.0;
  const double s = 1.0 - d2 / r2;
  return s * s * s;
}

}  // namespace

void pin_vertex(PartMesh& m, int vertex, const Eigen::Vector3d& target_mm, double radius_mm) {
  pin_vertices(m, {vertex}, {target_mm}, radius_mm);
}

void pin_vertices(PartMesh& m, const std::vector<int>& vertices, const std::vector<Eigen::Vector3d>& targets, double radius_mm) {
  const int n = static_cast<int>(vertices.size());
  if (n == 0 || radius_mm <= 0.0) return;
  const double r2 = radius_mm * radius_mm;
  std::vector<Eigen::Vector3d> origin;
  for (int v : vertices) origin.emplace_back(m.vertices_mm.row(v).transpose());
  Eigen::MatrixXd k(n, n);
  Eigen::MatrixXd delta(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      k(i, j) = falloff((origin[static_cast<std::size_t>(i)] - origin[static_cast<std::size_t>(j)]).squaredNorm(), r2);
    delta.row(i) = (targets[static_cast<std::size_t>(i)] - origin[static_cast<std::size_t>(i)]).transpose();
  }
  const Eigen::MatrixXd c = k.fullPivLu().solve(delta);
  for (Eigen::Index v = 0; v < m.vertices_mm.rows(); ++v) {
    const Eigen::Vector3d x = m.vertices_mm.row(v);
    for (int j = 0; j < n; ++j) {
      const double w = falloff((x - origin[static_cast<std::size_t>(j)]).squaredNorm(), r2);
      if (w > 0.0) m.vertices_mm.row(v) += w * c.row(j);
    }
  }
  for (int i = 0; i < n; ++i)
    m.vertices_mm.row(vertices[static_cast<std::size_t>(i)]) = targets[static_cast<std::size_t>(i)].transpose();  // exactly
  update_normals(m);
}

std::vector<Landmark> place_landmarks(Head& head, const synth::Pose& rest_mm, double radius_mm) {
  std::vector<Landmark> out;
  for (PartMesh& m : head.parts) {
    std::vector<int> vertices;
    std::vector<Eigen::Vector3d> targets;
    for (int s = 0; s < synth::kSensorCount; ++s) {
      const auto sensor = static_cast<synth::Sensor>(s);
      if (default_part_of(sensor) != m.part) continue;
      const Eigen::Vector3d target = rest_mm.row(s).transpose();
      const int v = nearest_vertex(m.vertices_mm, target);
      vertices.push_back(v);
      targets.push_back(target);
      out.push_back({sensor, m.part, v});
    }
    pin_vertices(m, vertices, targets, radius_mm);
  }
  std::sort(out.begin(), out.end(), [](const Landmark& a, const Landmark& b) { return a.sensor < b.sensor; });
  return out;
}

}  // namespace fayin::mesh
