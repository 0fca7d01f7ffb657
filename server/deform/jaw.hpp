#pragma once
// The jaw and the lower teeth are rigid and rotate about the jaw hinge (mesh::Head::jaw_hinge_mm, jaw_axis).
// No sensor sits on the jaw, so its angle is derived from the lower lip, which rides on it:
//
//   the jaw turns by the angle that moves the lower incisor point vertically by kJawShare of the lower
//   lip sensor's vertical displacement, that share clamped to [-kMaxJawDrop_mm, +kMaxJawRise_mm].
//
// kJawShare = 0.6: in Mandarin vowels and labials most of the lower lip's vertical travel is the jaw's, the
// rest the lip's own (the lower lip's DFFD adds that rest, its anchors riding on the jaw). The jaw closes by
// at most 1 mm at the incisors beyond the rest posture, whose teeth are apart.
#include <Eigen/Core>

#include "deform/sibson_weights.hpp"
#include "mesh/mesh.hpp"

namespace fayin::deform {

inline constexpr double kJawShare = 0.6;
inline constexpr double kMaxJawDrop_mm = 20.0;
inline constexpr double kMaxJawRise_mm = 1.0;

struct JawRig {
  Eigen::Vector3d hinge_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();       // unit
  Eigen::Vector3d incisor_mm = Eigen::Vector3d::Zero();  // the lower incisor point (rest)
};

// The rig of a head: its hinge and axis, and as incisor point the lower teeth's most anterior vertex (the
// jaw's when there are no lower teeth, the lower lip's landmark when there is neither).
JawRig jaw_rig(const mesh::Head& head);

// The jaw angle (radians, about rig.axis, right-handed) for a lower lip vertical displacement. Exactly 0 for 0.
double jaw_angle_rad(const JawRig& rig, double lower_lip_dz_mm);

// The rotation by angle_rad about the unit axis.
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double angle_rad);

// The displacement (R - I)(p - hinge) of a point p (a row) under the rotation R, given delta = R - I: the one
// jaw displacement of rigid parts and of the controls that ride on the jaw.
inline Eigen::RowVector3d rotation_displacement(const Eigen::Matrix3d& delta, const Eigen::RowVector3d& hinge_mm,
                                                const Eigen::RowVector3d& p_mm) {
  return (p_mm - hinge_mm) * delta.transpose();
}

// Adds to every row of inout (#V by 3) the displacement (R - I)(rest - hinge) of the rotation R, so that a
// zero angle leaves the rows bit for bit unchanged.
void add_rotation(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& hinge_mm, const Eigen::Ref<const Points>& rest_mm,
                  Eigen::Ref<Points> inout_mm);

}  // namespace fayin::deform
