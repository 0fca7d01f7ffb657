#pragma once
// The embedded default head: every part generated procedurally and deterministically (same rest pose,
// same bytes), in mm in the EMA head frame (x anterior, y left, z up, origin at the upper incisor edge),
// with adult proportions: dental arches ~50 mm wide at the molars and ~45 mm deep, a tongue filling the
// floor of the mouth under a vaulted palate, closed lips ~50 mm wide, a face ~150 mm wide and ~230 mm tall
// open at the lips, the jaw hinged at the condyles.
#include "mesh/mesh.hpp"
#include "synth/sensors.hpp"

namespace fayin::mesh {

// Radius (mm) of the neighbourhood that moves with a landmark when it is pinned to its rest position.
inline constexpr double kLandmarkPinRadiusMm = 8.0;

// rest_mm: the speaker's static-frame sensor positions (#sensors by 3, mm). The lips, lip line and tongue
// are shaped through them and each sensor's landmark vertex is pinned exactly onto its rest position.
Head default_head(const synth::Pose& rest_mm);

}  // namespace fayin::mesh
