#include "mesh/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

namespace fayin::mesh {

Vertices vertex_normals(const Vertices& v, const Triangles& t) {
  Vertices n = Vertices::Zero(v.rows(), 3);
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d a = v.row(t(f, 0)), b = v.row(t(f, 1)), c = v.row(t(f, 2));
    const Eigen::Vector3d area2 = (b - a).cross(c - a);  // length = twice the area: area weighting
    for (int k = 0; k < 3; ++k) n.row(t(f, k)) += area2.transpose();
  }
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    const double len = n.row(i).norm();
    if (len > 0.0)
      n.row(i) /= len;
    else
      n.row(i) = Eigen::RowVector3d(0.0, 0.0, 1.0);
  }
  return n;
}

void update_normals(PartMesh& m) { m.normals = vertex_normals(m.vertices_mm, m.triangles); }

double signed_volume_mm3(const Vertices& v, const Triangles& t) {
  double six_v = 0.0;
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d a = v.row(t(f, 0)), b = v.row(t(f, 1)), c = v.row(t(f, 2));
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

void flip_triangles(Triangles& t) { t.col(1).swap(t.col(2)); }

double winding_number(const Vertices& v, const Triangles& t, const Eigen::Vector3d& p) {
  double omega = 0.0;
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d a = Eigen::Vector3d(v.row(t(f, 0))) - p;
    const Eigen::Vector3d b = Eigen::Vector3d(v.row(t(f, 1))) - p;
    const Eigen::Vector3d c = Eigen::Vector3d(v.row(t(f, 2))) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega / (4.0 * std::numbers::pi);
}

int nearest_vertex(const Vertices& v, const Eigen::Vector3d& p) {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const double d2 = (Eigen::Vector3d(v.row(i)) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = static_cast<int>(i);
    }
  }
  return best;
}

int boundary_edge_count(const Triangles& t) {
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < t.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = t(f, k), b = t(f, (k + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  return static_cast<int>(std::count_if(uses.begin(), uses.end(), [](const auto& e) { return e.second != 2; }));
}

std::vector<Triangles> components(const Triangles& t, Eigen::Index vertex_count) {
  std::vector<int> parent(static_cast<std::size_t>(vertex_count));
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto root = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v)
      v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  for (Eigen::Index f = 0; f < t.rows(); ++f)
    for (int k = 1; k < 3; ++k) parent[static_cast<std::size_t>(root(t(f, k)))] = root(t(f, 0));
  std::map<int, std::vector<Eigen::Index>> by_root;
  for (Eigen::Index f = 0; f < t.rows(); ++f) by_root[root(t(f, 0))].push_back(f);
  std::vector<std::pair<Eigen::Index, std::vector<Eigen::Index>>> ordered;
  for (auto& [r, faces] : by_root) ordered.emplace_back(faces.front(), std::move(faces));
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Triangles> out;
  for (const auto& [first, faces] : ordered) {
    Triangles c(static_cast<Eigen::Index>(faces.size()), 3);
    for (std::size_t i = 0; i < faces.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = t.row(faces[i]);
    out.push_back(std::move(c));
  }
  return out;
}

void append(PartMesh& dst, const PartMesh& src) {
  const Eigen::Index nv = dst.vertices_mm.rows(), nt = dst.triangles.rows();
  dst.vertices_mm.conservativeResize(nv + src.vertices_mm.rows(), 3);
  dst.vertices_mm.bottomRows(src.vertices_mm.rows()) = src.vertices_mm;
  Vertices n = src.normals.rows() == src.vertices_mm.rows() ? src.normals : vertex_normals(src.vertices_mm, src.triangles);
  dst.normals.conservativeResize(nv + n.rows(), 3);
  dst.normals.bottomRows(n.rows()) = n;
  dst.triangles.conservativeResize(nt + src.triangles.rows(), 3);
  dst.triangles.bottomRows(src.triangles.rows()) = src.triangles.array() + static_cast<int>(nv);
}

void transform(PartMesh& m, double scale, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  for (Eigen::Index i = 0; i < m.vertices_mm.rows(); ++i) {
    m.vertices_mm.row(i) = (scale * r * Eigen::Vector3d(m.vertices_mm.row(i)) + t).transpose();
    if (i < m.normals.rows()) m.normals.row(i) = (r * Eigen::Vector3d(m.normals.row(i))).normalized().transpose();
  }
}

}  // namespace fayin::mesh
