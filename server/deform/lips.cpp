#include "deform/lips.hpp"

#include <algorithm>

#include "deform/phoneme_rule.hpp"

namespace fayin::deform {

double lip_closure_target(std::string_view phoneme) { return phoneme == "b" || phoneme == "p" || phoneme == "m" ? 1.0 : 0.0; }

double lip_closure(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params) {
  return std::clamp(blend_phoneme_rule(timeline, t_s, lip_closure_target, 0.0, params), 0.0, 1.0);
}

void close_lips(synth::Pose& displacement_mm, double closure) {
  if (!(closure > 0.0)) return;
  const auto upper = static_cast<Eigen::Index>(synth::Sensor::upper_lip), lower = static_cast<Eigen::Index>(synth::Sensor::lower_lip);
  const double s = displacement_mm(upper, 2) - displacement_mm(lower, 2);
  const double shift = closure * (std::min(s, -kLipPress_mm) - s);  // <= 0: the separation closes
  displacement_mm(upper, 2) += 0.5 * shift;
  displacement_mm(lower, 2) -= 0.5 * shift;
}

}  // namespace fayin::deform
