#pragma once
// The velum (soft palate with the uvula) has no sensor, so a rule moves it: it is raised (closing the nasal
// port) for oral phonemes and lowered for the nasals m, n, ng and in silence (breathing). The head's velum
// is taken to be modelled lowered, in its breathing rest position.
//
// Elevation e(t) in [0, 1] is blended from the timeline with the same dominance machinery as the sensors
// (eqs. 2–3, normalized as the cm model does; blend_phoneme_rule, phoneme_rule.hpp): every segment, and the silences before the first and
// after the last one, contributes its target (1 for oral phonemes, 0 for nasals and silence) with a dominance of amplitude 1 that falls to
// epsilon at the segment's start and end. The velum then bends upward and back about its attachment to the hard palate: a vertex turns by e
// · kVelumRaise_deg · min(1, d / L), d its distance from the attachment and L the velum's length, so the attachment stays joined and the
// uvula turns the most.
#include <Eigen/Core>

#include "deform/sibson_weights.hpp"
#include "mesh/mesh.hpp"
#include "synth/dominance.hpp"
#include "synth/timeline.hpp"

namespace fayin::deform {

inline constexpr double kVelumRaise_deg = 25.0;

struct VelumRig {
  Eigen::Vector3d hinge_mm = Eigen::Vector3d::Zero();  // the attachment: the velum's most anterior vertex
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();     // unit; a positive angle raises the uvula
  double length_mm = 1.0;                              // farthest vertex from the attachment
};

VelumRig velum_rig(const mesh::PartMesh& velum);

// True for the nasal phonemes (m, n, ng): the velum is lowered for them.
bool is_nasal(std::string_view phoneme);

// The velum's elevation at t_s, in [0, 1].
double velum_elevation(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params = {});

// out = the velum's rest vertices bent by elevation (0 leaves them bit for bit as they were).
void bend_velum(const VelumRig& rig, const Eigen::Ref<const Points>& rest_mm, double elevation, Eigen::Ref<Points> out_mm);

}  // namespace fayin::deform
