#pragma once
// The airway of the midsagittal cutaway (docs/render.md): the part of the cut face of the head that is air, not
// tissue — the oral cavity with the lip gap and the vestibules, the nasal cavity above the hard palate, the
// nasopharynx behind the velum and the pharynx down to the glottis. The head has no part for the airway's walls
// (no pharynx, no nasal cavity), so the cutaway draws the face's cut face as flesh everywhere inside the skin
// except inside this outline, which is drawn for the default head's anatomy (server/mesh/default_head.cpp): its
// roof runs inside the hard palate (the palate separates the oral and the nasal cavity), its floor inside the
// tongue, its front inside the lips, so that those parts' caps cover its edges; the velum hangs in it, free to
// move. The posterior pharyngeal wall follows VocalTractLab's JD3 speaker (reference/vocaltractlab/JD3.speaker,
// `pharynx`: about 71 mm behind the incisors at the height of the palate, leaning back 8° from vertical).
// The points at the front of the floor (behind the lower lip and the lower incisors) ride on the jaw.
#include <Eigen/Core>
#include <vector>

namespace fayin::render {

// The outline as (x, z) in mm in the plane y = 0, a simple polygon, for a frame whose jaw is turned by
// jaw_angle_rad about axis through hinge_mm (right-handed, as stream frames and posed_head.hpp turn it).
std::vector<Eigen::Vector2f> airway_outline_mm(double jaw_angle_rad, const Eigen::Vector3d& hinge_mm, const Eigen::Vector3d& axis);

}  // namespace fayin::render
