#include "mesh/tube.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "mesh/geometry.hpp"

namespace fayin::mesh {

PartMesh tube(Part part, const std::vector<Ring>& rings, const std::optional<Eigen::Vector3d>& start_pole,
              const std::optional<Eigen::Vector3d>& end_pole, const Eigen::Vector3d& inside_mm) {
  assert(!rings.empty() && rings.front().size() >= 3);
  const int r_count = static_cast<int>(rings.size());
  const int n = static_cast<int>(rings.front().size());
  const int nv = r_count * n + (start_pole ? 1 : 0) + (end_pole ? 1 : 0);
  const int nt = 2 * n * (r_count - 1) + (start_pole ? n : 0) + (end_pole ? n : 0);
  PartMesh m;
  m.part = part;
  m.vertices_mm.resize(nv, 3);
  m.triangles.resize(nt, 3);
  for (int r = 0; r < r_count; ++r) {
    assert(static_cast<int>(rings[static_cast<std::size_t>(r)].size()) == n);
    for (int i = 0; i < n; ++i) m.vertices_mm.row(r * n + i) = rings[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)].transpose();
  }
  int f = 0;
  for (int r = 0; r + 1 < r_count; ++r)
    for (int i = 0; i < n; ++i) {
      const int a = r * n + i, b = r * n + (i + 1) % n, c = (r + 1) * n + (i + 1) % n, d = (r + 1) * n + i;
      m.triangles.row(f++) << a, b, c;
      m.triangles.row(f++) << a, c, d;
    }
  int next = r_count * n;
  if (start_pole) {
    m.vertices_mm.row(next) = start_pole->transpose();
    for (int i = 0; i < n; ++i) m.triangles.row(f++) << next, (i + 1) % n, i;
    ++next;
  }
  if (end_pole) {
    m.vertices_mm.row(next) = end_pole->transpose();
    const int base = (r_count - 1) * n;
    for (int i = 0; i < n; ++i) m.triangles.row(f++) << next, base + i, base + (i + 1) % n;
  }
  assert(f == nt);
  if (start_pole && end_pole) {
    if (signed_volume_mm3(m.vertices_mm, m.triangles) < 0.0) flip_triangles(m.triangles);
  } else {
    // Open: the summed area vectors should point away from the interior point.
    update_normals(m);
    double facing = 0.0;
    for (Eigen::Index i = 0; i < m.vertices_mm.rows(); ++i) facing += m.normals.row(i).dot(m.vertices_mm.row(i) - inside_mm.transpose());
    if (facing < 0.0) flip_triangles(m.triangles);
  }
  update_normals(m);
  return m;
}

Spline::Spline(std::vector<Eigen::Vector3d> points, bool closed) : p_(std::move(points)), closed_(closed) { assert(p_.size() >= 2); }

Eigen::Vector3d Spline::at(double u) const {
  const int n = static_cast<int>(p_.size());
  const int segments = closed_ ? n : n - 1;
  const double s = std::clamp(u, 0.0, 1.0) * segments;
  const int i = std::min(static_cast<int>(std::floor(s)), segments - 1);
  const double t = s - i;
  auto point = [&](int k) -> const Eigen::Vector3d& {
    if (closed_) return p_[static_cast<std::size_t>(((k % n) + n) % n)];
    return p_[static_cast<std::size_t>(std::clamp(k, 0, n - 1))];
  };
  const Eigen::Vector3d& p0 = point(i - 1);
  const Eigen::Vector3d& p1 = point(i);
  const Eigen::Vector3d& p2 = point(i + 1);
  const Eigen::Vector3d& p3 = point(i + 2);
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3);
}

Eigen::Vector3d Spline::tangent(double u) const {
  constexpr double h = 1e-4;
  const double a = std::max(0.0, u - h), b = std::min(1.0, u + h);
  return (at(b) - at(a)).normalized();
}

std::vector<Eigen::Vector3d> Spline::resample(int n) const {
  constexpr int kDense = 4096;
  std::vector<Eigen::Vector3d> dense(kDense + 1);
  std::vector<double> length(kDense + 1, 0.0);
  for (int i = 0; i <= kDense; ++i) {
    dense[static_cast<std::size_t>(i)] = at(static_cast<double>(i) / kDense);
    if (i > 0)
      length[static_cast<std::size_t>(i)] =
          length[static_cast<std::size_t>(i - 1)] + (dense[static_cast<std::size_t>(i)] - dense[static_cast<std::size_t>(i - 1)]).norm();
  }
  const double total = length.back();
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n));
  const int steps = closed_ ? n : n - 1;
  std::size_t j = 0;
  for (int k = 0; k < n; ++k) {
    const double target = total * k / std::max(steps, 1);
    while (j + 1 < length.size() - 1 && length[j + 1] < target) ++j;
    const double seg = length[j + 1] - length[j];
    const double t = seg > 0.0 ? std::clamp((target - length[j]) / seg, 0.0, 1.0) : 0.0;
    out.push_back(dense[j] + t * (dense[j + 1] - dense[j]));
  }
  return out;
}

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  assert(xs.size() == ys.size() && xs.size() >= 2);
  const std::size_t n = xs.size();
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  std::size_t i = 0;
  while (xs[i + 1] < x) ++i;
  // Cubic Hermite with finite-difference slopes (Catmull-Rom on a non-uniform grid).
  auto slope = [&](std::size_t k) {
    if (k == 0) return (ys[1] - ys[0]) / (xs[1] - xs[0]);
    if (k == n - 1) return (ys[n - 1] - ys[n - 2]) / (xs[n - 1] - xs[n - 2]);
    return (ys[k + 1] - ys[k - 1]) / (xs[k + 1] - xs[k - 1]);
  };
  const double h = xs[i + 1] - xs[i];
  const double t = (x - xs[i]) / h, t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * ys[i] + (t3 - 2 * t2 + t) * h * slope(i) + (-2 * t3 + 3 * t2) * ys[i + 1] + (t3 - t2) * h * slope(i + 1);
}

}  // namespace fayin::mesh
