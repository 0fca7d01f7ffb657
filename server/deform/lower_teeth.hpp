#pragma once
// Keeps the tongue out of the lower teeth. The lower teeth turn rigidly with the jaw, so their floor is
// taken in the jaw's rest frame: a tongue vertex is turned back by the frame's jaw rotation, and when it lies
// between the lowest and the highest surface of the lower teeth above its (x, y) (inside a tooth's crown or
// just under its top), it is lifted to the highest surface + kLowerTeethClearance_mm and turned forward
// again. Vertices already inside the lower teeth (by winding number) in the rest pose (modelling overlaps of
// the head) are left to their DFFD motion, and vertices in the band but outside at rest are lifted no
// higher than their rest z, so that a zero displacement still leaves every vertex where it was.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "deform/sibson_weights.hpp"
#include "deform/surface_field.hpp"
#include "mesh/mesh.hpp"

namespace fayin::deform {

inline constexpr double kLowerTeethClearance_mm = 0.3;

struct LowerTeethFloor {
  SurfaceField surface;                   // the lower teeth at rest (jaw angle 0)
  const mesh::PartMesh* teeth = nullptr;  // the head's lower teeth (for the rest-pose containment test)
  bool empty() const { return surface.empty(); }
};

LowerTeethFloor lower_teeth_floor(const mesh::Head& head);

// Per tongue vertex, the highest a lift may take it: -infinity when its rest position is already inside the
// lower teeth (generalised winding number > 0.5: never lifted), its rest z when it is in the band but
// outside, +infinity otherwise (lifted to the top).
std::vector<double> lower_teeth_lift_caps(const LowerTeethFloor& floor, const Eigen::Ref<const Points>& tongue_rest_mm);

// Lifts the listed rows of inout_mm that lie within the band of the lower teeth turned by jaw_rotation about
// hinge_mm onto its top; returns how many were moved.
std::size_t lift_above_lower_teeth(const LowerTeethFloor& floor, const std::vector<double>& lift_cap_mm, const std::vector<int>& rows,
                                   const Eigen::Matrix3d& jaw_rotation, const Eigen::Vector3d& hinge_mm, Eigen::Ref<Points> inout_mm);

}  // namespace fayin::deform
