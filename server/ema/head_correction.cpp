#include "ema/head_correction.hpp"

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace fayin::ema {

RigidMotion rigid_fit(const ReferencePose& from, const ReferencePose& to) {
  const Eigen::Matrix3d src = from.transpose();
  const Eigen::Matrix3d dst = to.transpose();
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, false);  // Kabsch: no scaling
  return {t.topLeftCorner<3, 3>(), t.topRightCorner<3, 1>()};
}

synth::Pose apply(const RigidMotion& m, const synth::Pose& pose) {
  synth::Pose out = (pose * m.rotation.transpose()).rowwise() + m.translation.transpose();
  return out;
}

ReferencePose apply(const RigidMotion& m, const ReferencePose& pose) {
  ReferencePose out = (pose * m.rotation.transpose()).rowwise() + m.translation.transpose();
  return out;
}

std::expected<void, EmaError> head_correct(std::vector<synth::Pose>& articulatory, std::vector<ReferencePose>& references,
                                           const ReferencePose& static_references, std::string_view name) {
  for (std::size_t f = 0; f < references.size(); ++f) {
    const ReferencePose centred = references[f].rowwise() - references[f].colwise().mean();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(centred);
    if (svd.singularValues()(1) < kMinReferenceSpread_mm)
      return std::unexpected(
          EmaError{fmt::format("ema: {}: frame {}: reference sensors are (nearly) collinear or coincide "
                               "(expected three distinct, non-collinear references)",
                               name, f)});
    const RigidMotion m = rigid_fit(references[f], static_references);
    articulatory[f] = apply(m, articulatory[f]);
    references[f] = apply(m, references[f]);
  }
  return {};
}

}  // namespace fayin::ema
