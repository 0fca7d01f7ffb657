#pragma once
// The jaw and the lower teeth are rigid and rotate about the jaw hinge (mesh::Head::jaw_hinge_mm, jaw_axis).
// No sensor sits on the jaw, so its angle is derived from the lower lip, which rides on it:
//
//   the jaw turns by the angle that moves the lower incisor point vertically by kJawShare of the lower
//   lip sensor's vertical displacement, that share clamped to [-kMaxJawDrop_mm, +kMaxJawRise_mm].
//
// kJawShare = 0.6: in Mandarin vowels and labials most of the lower lip's vertical travel is the jaw's, the
// rest the lip's own (the lower lip's DFFD adds that rest, its anchors riding on the jaw). The jaw closes by
// at most 1 mm at the incisors beyond the rest posture, whose teeth are apart.
//
// A vowel opens the jaw at least as far as VocalTractLab's MRI-fitted speaker JD3 opens it for that vowel
// (data/default_speaker/jaw.tsv, derived by derive_targets.py): the floor f(t) is blended from the timeline
// (blend_phoneme_rule, phoneme_rule.hpp; a vowel's target its jaw.tsv drop, a consonant's and silence's 0), and
// the incisor drops by max(kJawShare of the lower lip's drop, f(t)). The lower lip's share alone opened /a/ 5.6 mm
// where JD3 opens it 8.6. Consonants keep the lip's share: JD3's consonant shapes open the jaw 7.0 mm for its
// dental fricative, more than for its /i/ (4.3), where the literature has the jaw of the sibilants highest
// (data/default_speaker/SOURCES.md, "The jaw of the vowels").
#include <Eigen/Core>
#include <string_view>

#include "deform/sibson_weights.hpp"
#include "mesh/mesh.hpp"
#include "synth/dominance.hpp"
#include "synth/timeline.hpp"

namespace fayin::deform {

inline constexpr double kJawShare = 0.6;
inline constexpr double kMaxJawDrop_mm = 20.0;
inline constexpr double kMaxJawRise_mm = 1.0;

struct JawRig {
  Eigen::Vector3d hinge_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();       // unit
  Eigen::Vector3d incisor_mm = Eigen::Vector3d::Zero();  // the lower incisor point (rest)
};

// The rig of a head: its hinge and axis, and as incisor point the lower teeth's most anterior vertex (the
// jaw's when there are no lower teeth, the lower lip's landmark when there is neither).
JawRig jaw_rig(const mesh::Head& head);

// The jaw angle (radians, about rig.axis, right-handed) for a lower lip vertical displacement and the vowels'
// floor (mm of incisor drop, >= 0). Exactly 0 for 0 and 0.
double jaw_angle_rad(const JawRig& rig, double lower_lip_dz_mm, double floor_mm = 0.0);

// A vowel's jaw opening from jaw.tsv (mm, > 0), 0 for a consonant or an id it does not list.
double vowel_jaw_drop_mm(std::string_view phoneme);

// The vowels' floor f(t) at t_s (mm, >= 0).
double jaw_floor_mm(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params = {});

// The rotation by angle_rad about the unit axis.
Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double angle_rad);

// The displacement (R - I)(p - hinge) of a point p (a row) under the rotation R, given delta = R - I: the one
// jaw displacement of rigid parts and of the controls that ride on the jaw.
inline Eigen::RowVector3d rotation_displacement(const Eigen::Matrix3d& delta, const Eigen::RowVector3d& hinge_mm,
                                                const Eigen::RowVector3d& p_mm) {
  return (p_mm - hinge_mm) * delta.transpose();
}

// Adds to every row of inout (#V by 3) the displacement (R - I)(rest - hinge) of the rotation R, so that a
// zero angle leaves the rows bit for bit unchanged.
void add_rotation(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& hinge_mm, const Eigen::Ref<const Points>& rest_mm,
                  Eigen::Ref<Points> inout_mm);

}  // namespace fayin::deform
