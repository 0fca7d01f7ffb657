#include "deform/velum.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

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
  double weighted = 0;
  double total = 0;
  auto add = [&](double target, double start_s, double key_s, double end_s) {
    const double d = synth::dominance_at(synth::make_dominance(1.0, start_s, key_s, end_s, params), t_s);  // eqs. 2–3
    weighted += target * d;
    total += d;
  };
  const auto& segments = timeline.phonemes;
  const double first = segments.empty() ? timeline.duration_s : segments.front().start_s;
  const double last = segments.empty() ? timeline.duration_s : segments.back().end_s;
  if (first > 0) add(0.0, 0.0, 0.5 * first, first);  // leading silence: breathing, lowered
  for (const synth::TimedPhoneme& p : segments) add(is_nasal(p.phoneme) ? 0.0 : 1.0, p.start_s, p.key_s, p.end_s);
  if (timeline.duration_s > last) add(0.0, last, 0.5 * (last + timeline.duration_s), timeline.duration_s);
  if (!(total > 0)) return 0.0;
  return std::clamp(weighted / total, 0.0, 1.0);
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
