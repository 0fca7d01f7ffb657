#include "deform/jaw.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "deform/control_layout.hpp"

namespace fayin::deform {

JawRig jaw_rig(const mesh::Head& head) {
  JawRig rig;
  rig.hinge_mm = head.jaw_hinge_mm;
  rig.axis = head.jaw_axis.norm() > 0 ? head.jaw_axis.normalized() : Eigen::Vector3d::UnitY();
  const mesh::PartMesh* part = head.find(mesh::Part::lower_teeth);
  if (part == nullptr || part->vertices_mm.rows() == 0) part = head.find(mesh::Part::jaw);
  if (part != nullptr && part->vertices_mm.rows() > 0) {
    Eigen::Index front = 0;
    part->vertices_mm.col(0).maxCoeff(&front);
    rig.incisor_mm = part->vertices_mm.row(front).transpose();
  } else if (auto lip = landmark_position(head, synth::Sensor::lower_lip)) {
    rig.incisor_mm = *lip;
  }
  return rig;
}

double jaw_angle_rad(const JawRig& rig, double lower_lip_dz_mm) {
  const double d = std::clamp(kJawShare * lower_lip_dz_mm, -kMaxJawDrop_mm, kMaxJawRise_mm);
  if (d == 0.0) return 0.0;
  // Rodrigues: the incisor's vertical displacement is A (cos t - 1) + B sin t, with r = incisor - hinge.
  const Eigen::Vector3d r = rig.incisor_mm - rig.hinge_mm;
  const Eigen::Vector3d& a = rig.axis;
  const double A = r.z() - a.z() * a.dot(r);
  const double B = a.cross(r).z();
  const double C = std::hypot(A, B);
  if (!(C > 0)) return 0.0;  // the incisor is on the axis: no angle moves it
  const double phi = std::atan2(B, A);
  const double spread = std::acos(std::clamp((d + A) / C, -1.0, 1.0));
  auto wrap = [](double t) { return std::remainder(t, 2.0 * std::numbers::pi); };
  const double t1 = wrap(phi + spread);
  const double t2 = wrap(phi - spread);
  return std::abs(t1) < std::abs(t2) ? t1 : t2;
}

Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
}

void add_rotation(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& hinge_mm, const Eigen::Ref<const Points>& rest_mm,
                  Eigen::Ref<Points> inout_mm) {
  const Eigen::Matrix3d delta = rotation - Eigen::Matrix3d::Identity();
  if (delta.isZero(0.0)) return;
  const Eigen::RowVector3d h = hinge_mm.transpose();
  for (Eigen::Index i = 0; i < rest_mm.rows(); ++i) inout_mm.row(i) += rotation_displacement(delta, h, rest_mm.row(i));
}

}  // namespace fayin::deform
