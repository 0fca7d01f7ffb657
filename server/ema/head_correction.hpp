#pragma once
// Head-motion correction from the reference sensors (H1 nose bridge, H2/H3 behind the ears): for every
// frame, the rigid motion (rotation + translation, no scale) that best maps the frame's reference positions
// onto their static-stretch positions in the least-squares sense (Kabsch 1976; Umeyama 1991, via
// Eigen::umeyama), applied to every sensor of that frame.
#include <Eigen/Core>
#include <expected>
#include <span>
#include <vector>

#include "ema/ema_error.hpp"
#include "synth/sensors.hpp"

namespace fayin::ema {

// Reference positions of one frame: #references (3) by 3, mm.
using ReferencePose = Eigen::Matrix<double, synth::kReferenceCount, 3, Eigen::RowMajor>;

struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// The motion m minimizing sum_i |m(from_i) - to_i|^2 over rotations (det +1) and translations.
RigidMotion rigid_fit(const ReferencePose& from, const ReferencePose& to);

// Applies m to every row (a point) of a pose.
synth::Pose apply(const RigidMotion& m, const synth::Pose& pose);
ReferencePose apply(const RigidMotion& m, const ReferencePose& pose);

// References closer than this to collinear (smallest singular value of the centred set, mm) cannot fix a
// rotation.
inline constexpr double kMinReferenceSpread_mm = 1.0;

// Corrects every frame in place: articulatory[f] and references[f] are moved by the rigid fit of
// references[f] onto static_references. Fails (naming frame f) when a frame's references are degenerate.
std::expected<void, EmaError> head_correct(std::vector<synth::Pose>& articulatory, std::vector<ReferencePose>& references,
                                           const ReferencePose& static_references, std::string_view name);

}  // namespace fayin::ema
