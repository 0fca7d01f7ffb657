#include "deform/lower_teeth.hpp"

#include <algorithm>
#include <limits>

#include "mesh/geometry.hpp"

namespace fayin::deform {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Whether a point of the jaw's rest frame lies within the band of the lower teeth above its (x, y).
bool in_band(const SurfaceField& surface, const Eigen::Vector3d& q, double& top_mm) {
  // The bucket's bounds reject most points without touching a triangle.
  const SurfaceSpan b = surface.bounds_at(q.x(), q.y());
  if (b.empty() || !(q.z() > b.lowest_mm) || !(q.z() < b.highest_mm + kLowerTeethClearance_mm)) return false;
  const SurfaceSpan s = surface.span_at(q.x(), q.y());
  if (s.empty()) return false;
  top_mm = s.highest_mm + kLowerTeethClearance_mm;
  return q.z() > s.lowest_mm && q.z() < top_mm;
}

}  // namespace

LowerTeethFloor lower_teeth_floor(const mesh::Head& head) {
  LowerTeethFloor floor;
  if (const mesh::PartMesh* m = head.find(mesh::Part::lower_teeth); m != nullptr && m->triangles.rows() > 0) {
    floor.surface = SurfaceField({m});
    floor.teeth = m;
  }
  return floor;
}

std::vector<double> lower_teeth_lift_caps(const LowerTeethFloor& floor, const Eigen::Ref<const Points>& tongue_rest_mm) {
  std::vector<double> caps(static_cast<std::size_t>(tongue_rest_mm.rows()), kInfinity);
  if (floor.empty()) return caps;
  double top = 0;
  constexpr double kInsideWinding = 0.5;
  for (Eigen::Index i = 0; i < tongue_rest_mm.rows(); ++i) {
    const Eigen::Vector3d p = tongue_rest_mm.row(i).transpose();
    if (!in_band(floor.surface, p, top)) continue;
    const bool inside = mesh::winding_number(floor.teeth->vertices_mm, floor.teeth->triangles, p) > kInsideWinding;
    caps[static_cast<std::size_t>(i)] = inside ? -kInfinity : p.z();
  }
  return caps;
}

std::size_t lift_above_lower_teeth(const LowerTeethFloor& floor, const std::vector<double>& lift_cap_mm, const std::vector<int>& rows,
                                   const Eigen::Matrix3d& jaw_rotation, const Eigen::Vector3d& hinge_mm, Eigen::Ref<Points> inout_mm) {
  if (floor.empty()) return 0;
  std::size_t moved = 0;
  double top = 0;
  const bool turned = !jaw_rotation.isIdentity(0.0);
  for (int i : rows) {
    const double cap = lift_cap_mm[static_cast<std::size_t>(i)];
    if (cap == -kInfinity) continue;
    const Eigen::Vector3d p = inout_mm.row(i).transpose();
    // Into the jaw's rest frame and back; with the jaw at rest not even by rounding, so that a vertex at its
    // rest position stays there bit for bit.
    Eigen::Vector3d q = turned ? Eigen::Vector3d(jaw_rotation.transpose() * (p - hinge_mm) + hinge_mm) : p;
    if (!in_band(floor.surface, q, top)) continue;
    const double target = std::min(top, cap);
    if (!(q.z() < target)) continue;
    q.z() = target;
    if (turned) q = jaw_rotation * (q - hinge_mm) + hinge_mm;
    inout_mm.row(i) = q.transpose();
    ++moved;
  }
  return moved;
}

}  // namespace fayin::deform
