#pragma once
// The one topology every procedural part is made of: a stack of closed rings, optionally closed at either
// end by a pole vertex. With both poles the result is watertight; triangles are oriented outward by
// signed volume (closed) or away from a given interior point (open).
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mesh/mesh.hpp"

namespace fayin::mesh {

using Ring = std::vector<Eigen::Vector3d>;

// rings: #R rings of the same #N >= 3 points each, consecutive rings adjacent. Normals are set.
// inside_mm: for an open tube, a point the surface should face away from; ignored when closed.
PartMesh tube(Part part, const std::vector<Ring>& rings, const std::optional<Eigen::Vector3d>& start_pole,
              const std::optional<Eigen::Vector3d>& end_pole, const Eigen::Vector3d& inside_mm = Eigen::Vector3d::Zero());

// A smooth curve through control points (uniform Catmull-Rom), sampled at u in [0, 1].
class Spline {
 public:
  explicit Spline(std::vector<Eigen::Vector3d> points, bool closed = false);
  Eigen::Vector3d at(double u) const;
  Eigen::Vector3d tangent(double u) const;  // unit
  // n points equally spaced by arc length (closed: without repeating the first).
  std::vector<Eigen::Vector3d> resample(int n) const;

 private:
  std::vector<Eigen::Vector3d> p_;
  bool closed_;
};

// Piecewise-cubic interpolation of a table (xs increasing), clamped at the ends.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x);

}  // namespace fayin::mesh
