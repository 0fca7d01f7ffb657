#include "deform/surface_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fayin::deform {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A triangle whose xy projection is thinner than this (a vertical wall) has no height over a point.
constexpr double kMinProjectedArea = 1e-12;

}  // namespace

SurfaceField::SurfaceField(const std::vector<const mesh::PartMesh*>& parts) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInfinity), hi = Eigen::Vector2d::Constant(-kInfinity);
  for (const mesh::PartMesh* m : parts) {
    if (m == nullptr) continue;
    for (Eigen::Index t = 0; t < m->triangles.rows(); ++t) {
      Triangle tri{m->vertices_mm.row(m->triangles(t, 0)).transpose(),
                   m->vertices_mm.row(m->triangles(t, 1)).transpose(),
                   m->vertices_mm.row(m->triangles(t, 2)).transpose(),
                   {},
                   {}};
      tri.lo = tri.a.head<2>().cwiseMin(tri.b.head<2>()).cwiseMin(tri.c.head<2>());
      tri.hi = tri.a.head<2>().cwiseMax(tri.b.head<2>()).cwiseMax(tri.c.head<2>());
      lo = lo.cwiseMin(tri.lo);
      hi = hi.cwiseMax(tri.hi);
      triangles_.push_back(tri);
    }
  }
  if (triangles_.empty()) return;
  origin_mm_ = lo;
  top_mm_ = hi;
  const Eigen::Vector2d extent = hi - lo;
  bucket_mm_ = std::max({kSurfaceBucket_mm, extent.x() / kMaxSurfaceBuckets, extent.y() / kMaxSurfaceBuckets});
  n_ = ((extent / bucket_mm_).array().floor().cast<int>() + 1).min(kMaxSurfaceBuckets);
  buckets_.resize(static_cast<std::size_t>(n_.x()) * static_cast<std::size_t>(n_.y()));
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const Eigen::Vector2i a = bucket(triangles_[i].lo.x(), triangles_[i].lo.y());
    const Eigen::Vector2i b = bucket(triangles_[i].hi.x(), triangles_[i].hi.y());
    for (int x = a.x(); x <= b.x(); ++x)
      for (int y = a.y(); y <= b.y(); ++y)
        buckets_[static_cast<std::size_t>(x) * static_cast<std::size_t>(n_.y()) + static_cast<std::size_t>(y)].push_back(i);
  }
  bucket_bounds_.assign(buckets_.size(), SurfaceSpan{kInfinity, -kInfinity});
  for (std::size_t k = 0; k < buckets_.size(); ++k)
    for (std::size_t i : buckets_[k]) {
      const Triangle& t = triangles_[i];
      bucket_bounds_[k].lowest_mm = std::min({bucket_bounds_[k].lowest_mm, t.a.z(), t.b.z(), t.c.z()});
      bucket_bounds_[k].highest_mm = std::max({bucket_bounds_[k].highest_mm, t.a.z(), t.b.z(), t.c.z()});
    }
}

SurfaceSpan SurfaceField::bounds_at(double x_mm, double y_mm) const {
  if (!covers(x_mm, y_mm)) return SurfaceSpan{kInfinity, -kInfinity};
  const Eigen::Vector2i c = bucket(x_mm, y_mm);
  return bucket_bounds_[static_cast<std::size_t>(c.x()) * static_cast<std::size_t>(n_.y()) + static_cast<std::size_t>(c.y())];
}

Eigen::Vector2i SurfaceField::bucket(double x_mm, double y_mm) const {
  const Eigen::Vector2i c(static_cast<int>(std::floor((x_mm - origin_mm_.x()) / bucket_mm_)),
                          static_cast<int>(std::floor((y_mm - origin_mm_.y()) / bucket_mm_)));
  return c.cwiseMax(0).cwiseMin(n_ - Eigen::Vector2i::Ones());
}

bool SurfaceField::covers(double x_mm, double y_mm) const {
  return !empty() && x_mm >= origin_mm_.x() && x_mm <= top_mm_.x() && y_mm >= origin_mm_.y() && y_mm <= top_mm_.y();
}

SurfaceSpan SurfaceField::span_at(double x_mm, double y_mm) const {
  SurfaceSpan s{kInfinity, -kInfinity};
  if (!covers(x_mm, y_mm)) return s;
  const Eigen::Vector2i c = bucket(x_mm, y_mm);
  const Eigen::Vector2d q(x_mm, y_mm);
  for (std::size_t i : buckets_[static_cast<std::size_t>(c.x()) * static_cast<std::size_t>(n_.y()) + static_cast<std::size_t>(c.y())]) {
    const Triangle& t = triangles_[i];
    if (q.x() < t.lo.x() || q.y() < t.lo.y() || q.x() > t.hi.x() || q.y() > t.hi.y()) continue;
    const Eigen::Vector2d e1 = (t.b - t.a).head<2>(), e2 = (t.c - t.a).head<2>(), r = q - t.a.head<2>();
    const double det = e1.x() * e2.y() - e1.y() * e2.x();
    if (std::abs(det) < kMinProjectedArea) continue;
    const double u = (r.x() * e2.y() - r.y() * e2.x()) / det, v = (e1.x() * r.y() - e1.y() * r.x()) / det;
    if (u < 0 || v < 0 || u + v > 1) continue;
    const double z = t.a.z() + u * (t.b.z() - t.a.z()) + v * (t.c.z() - t.a.z());
    s.lowest_mm = std::min(s.lowest_mm, z);
    s.highest_mm = std::max(s.highest_mm, z);
  }
  return s;
}

}  // namespace fayin::deform
