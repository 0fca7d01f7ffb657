#pragma once
// A quantity that no sensor measures (the velum's elevation, the tongue sides' bracing), blended from a
// timeline with the same dominance machinery as the sensors (eqs. 2–3, normalized as the cm model does):
// every segment, and the silences before the first and after the last one, contributes its target with a
// dominance of amplitude 1 that falls to epsilon at the segment's start and end.
#include <string_view>

#include "synth/dominance.hpp"
#include "synth/timeline.hpp"

namespace fayin::deform {

using PhonemeTarget = double (*)(std::string_view phoneme);

// The blended value at t_s: sum(target · D) / sum(D), silence_target where nothing is spoken; 0 when no
// dominance reaches t_s.
double blend_phoneme_rule(const synth::Timeline& timeline, double t_s, PhonemeTarget target, double silence_target,
                          const synth::CoarticulationParams& params);

}  // namespace fayin::deform
