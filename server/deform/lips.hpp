#pragma once
// The lips' closure for the labial stops and nasal (b p m). The lips meet for them, every time: that contact is
// what a child sees of p and m. The cm blend, which lets the neighbours' dominance reach into the closure,
// stopped short of it: in bā (table timing) the lip sensors came 0.2 mm closer at b's key frame where its targets press them
// 3 mm past contact, and the lips stayed 0.6 mm apart. So a rule closes them, as the roof clamp stops the tongue:
//
//   the closure c(t) in [0, 1] is blended from the timeline (blend_phoneme_rule, phoneme_rule.hpp: target 1 for
//   b p m, 0 for every other phoneme and silence); where the lip sensors' vertical separation s (upper z less
//   lower z, from rest) is above -kLipPress_mm, c draws it towards -kLipPress_mm, each lip half the way:
//   s' = s + c (min(s, -kLipPress_mm) - s).
//
// kLipPress_mm = 1 closes a head whose lips rest up to 1 mm apart (the default head's rest 0.8 mm); a
// separation already past it (a closure reached by the sensors) is left as it is. The rule moves the lip
// sensors' inputs, so a viewer rebuilding frames from the stream's drivers gets the same closed lips.
#include <string_view>

#include "synth/dominance.hpp"
#include "synth/sensors.hpp"
#include "synth/timeline.hpp"

namespace fayin::deform {

inline constexpr double kLipPress_mm = 1.0;

// 1 for the labial closures b p m, else 0.
double lip_closure_target(std::string_view phoneme);

// The closure c(t) at t_s, in [0, 1].
double lip_closure(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params = {});

// Moves the upper and lower lip sensors' vertical displacements towards contact by closure (0 leaves them bit
// for bit as they were).
void close_lips(synth::Pose& displacement_mm, double closure);

}  // namespace fayin::deform
