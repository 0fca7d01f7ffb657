#pragma once
// The surfaces of a set of triangles seen along z: for a point (x, y), the lowest and the highest z at
// which any triangle whose xy projection contains the point crosses the vertical through it. Exact
// (barycentric in the projection, with the triangle's own plane); the triangles are bucketed on a coarse xy
// grid for speed only. Used for the roof of the mouth (the lowest surface of palate and upper teeth) and the
// floor the lower teeth make (their highest surface, in the jaw's rest frame).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "mesh/mesh.hpp"

namespace fayin::deform {

inline constexpr double kSurfaceBucket_mm = 2.0;
// Bounded like the roof: a head spans ~250 mm, so 2 mm buckets need at most 125 x 125.
inline constexpr int kMaxSurfaceBuckets = 512;

struct SurfaceSpan {
  double lowest_mm;   // +infinity when no triangle lies over the point
  double highest_mm;  // -infinity when no triangle lies over the point
  bool empty() const { return !(lowest_mm <= highest_mm); }
};

class SurfaceField {
 public:
  SurfaceField() = default;
  // The triangles of every listed part (parts with no triangles are skipped).
  explicit SurfaceField(const std::vector<const mesh::PartMesh*>& parts);

  bool empty() const { return triangles_.empty(); }
  SurfaceSpan span_at(double x_mm, double y_mm) const;
  // Cheap bounds of span_at over (x, y)'s bucket: the lowest and highest z of any triangle listed there
  // (never inside the exact span; empty outside the field).
  SurfaceSpan bounds_at(double x_mm, double y_mm) const;
  // Whether (x, y) is inside the xy bounding box of the triangles (a cheap first test).
  bool covers(double x_mm, double y_mm) const;

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c;
    Eigen::Vector2d lo, hi;
  };
  Eigen::Vector2i bucket(double x_mm, double y_mm) const;
  std::vector<Triangle> triangles_;
  Eigen::Vector2d origin_mm_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d top_mm_ = Eigen::Vector2d::Zero();
  double bucket_mm_ = kSurfaceBucket_mm;
  Eigen::Vector2i n_ = Eigen::Vector2i::Zero();
  std::vector<std::vector<std::size_t>> buckets_;  // n_.x() * n_.y(), row ix * n_.y() + iy
  std::vector<SurfaceSpan> bucket_bounds_;         // per bucket
};

}  // namespace fayin::deform
