#include "deform/velum.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "deform/phoneme_rule.hpp"
#include "text/phoneme.hpp"

namespace fayin::deform {

VelumRig velum_rig(const mesh::PartMesh& velum) {
  VelumRig rig;
  if (velum.vertices_mm.rows() == 0) return rig;
  Eigen::Index front = 0;
  velum.vertices_mm.col(0).maxCoeff(&front);
  rig.hinge_mm = velum.vertices_mm.row(front).transpose();
  Eigen::Index far = 0;
  rig.length_mm =
      std::max(1e-6, std::sqrt((velum.vertices_mm.rowwise() - rig.hinge_mm.transpose()).rowwise().squaredNorm().maxCoeff(&far)));
  // Pick the sense of the lateral axis that lifts the farthest vertex (the uvula).
  const Eigen::Vector3d tip = velum.vertices_mm.row(far).transpose() - rig.hinge_mm;
  const Eigen::Vector3d lifted = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) * tip;
  rig.axis = lifted.z() >= tip.z() ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(-Eigen::Vector3d::UnitY());
  return rig;
}

bool is_nasal(std::string_view phoneme) {
  const text::Phoneme* p = text::find_phoneme(phoneme);
  return p != nullptr && p->manner == text::Manner::nasal;
}

double velum_elevation(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params) {
  // Lowered (0) in silence: breathing.
  const PhonemeTarget target = [](std::string_view phoneme) { return is_nasal(phoneme) ? 0.0 : 1.0; };
  return std::clamp(blend_phoneme_rule(timeline, t_s, target, 0.0, params), 0.0, 1.0);
}

void bend_velum(const VelumRig& rig, const Eigen::Ref<const Points>& rest_mm, double elevation, Eigen::Ref<Points> out_mm) {
  out_mm = rest_mm;
  if (elevation == 0.0) return;
  const double max_rad = elevation * kVelumRaise_deg * std::numbers::pi / 180.0;
  const Eigen::RowVector3d h = rig.hinge_mm.transpose();
  for (Eigen::Index i = 0; i < rest_mm.rows(); ++i) {
    const Eigen::RowVector3d r = rest_mm.row(i) - h;
    const double angle = max_rad * std::min(1.0, r.norm() / rig.length_mm);
    out_mm.row(i) = h + (Eigen::AngleAxisd(angle, rig.axis) * r.transpose()).transpose();
  }
}

}  // namespace fayin::deform
