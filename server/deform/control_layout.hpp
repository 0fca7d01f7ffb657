#pragma once
// Which sensors drive which part of the head, and where each part's DFFD control points sit in the rest
// pose (DESIGN §3): the part's sensors at their landmark vertices, plus anchors in a box 15 % outside the
// part's bounding box and a second box farther out, so that every vertex lies well inside the control hull.
#include <expected>
#include <span>
#include <string>
#include <vector>

#include "deform/sibson_weights.hpp"
#include "mesh/mesh.hpp"
#include "synth/sensors.hpp"

namespace fayin::deform {

// How a part moves.
enum class Motion {
  dffd,   // X = X0 + W·ΔP over its control points (face, lips, tongue)
  fixed,  // never moves (upper teeth, hard palate)
  jaw,    // rotates rigidly about the jaw hinge (jaw, lower teeth)
  velum,  // bends up for oral and down for nasal phonemes (velum; no sensor drives it)
};
Motion part_motion(mesh::Part part);

// The part's name, mesh::part_infos()[part].name ("upper_lip").
std::string_view part_name(mesh::Part part);

// The sensors whose displacement moves a DFFD part: tongue <- tip, body, root; upper lip <- upper lip and
// corners; lower lip <- lower lip and corners; face <- both lips and corners. Empty for other parts.
std::span<const synth::Sensor> driving_sensors(mesh::Part part);

// How one control point moves in a frame.
enum class Rig {
  sensor,  // by its sensor's displacement
  fixed,   // not at all (an anchor)
  jaw,     // rigidly with the jaw (the lower lip's anchors, the face's anchors below the mouth and the
           // tongue's floor anchors: the tongue's root sits on the jaw, so opening it carries the tongue along)
  apex,    // the tongue's apex (its most anterior vertex): no sensor is on it, so it follows the tip sensor at
           // its rest distance and turns with the blade, kApexTurnGain times as far (tongue_apex_displacement)
};

// The apex turns this many times as far as the blade (the direction from the body sensor to the tip sensor in
// the midsagittal plane) turns from rest: the tip is more mobile than the blade (its own longitudinal muscles
// raise and curl it), and with a gain of 2 a blade raised towards the post-alveolar roof (zh ch sh) points the
// apex up at it while a blade level behind the incisors (z c s) keeps it pointing forward. No sensor measures
// the apex; this is a rule, chosen by looking at the default head (docs/head.md "The tongue's tip").
inline constexpr double kApexTurnGain = 2.0;
// The turn is limited to this (rad), so that no frame folds the tip back over the blade; and it is never
// negative: at rest the apex lies against the lower incisors, and a blade tilted down (j q x raise the body,
// not the tip) leaves it there rather than turning it into the teeth.
inline constexpr double kApexMaxTurn_rad = 2.0;

struct PartControls {
  mesh::Part part = mesh::Part::face;
  Points rest_mm;                   // #C by 3
  std::vector<Rig> rig;             // per control
  std::vector<int> sensor;          // per control: the synth::Sensor index when rig == sensor, else -1
  std::size_t sensor_controls = 0;  // how many controls follow a sensor (they come first)
  // The tongue's apex rule (Rig::apex): the rest offset of the apex from the tip sensor and of the tip sensor
  // from the body sensor.
  Eigen::Vector3d apex_from_tip_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d blade_rest_mm = Eigen::Vector3d::UnitX();
};

// ΔP of the apex control from the tip's and the body's sensor displacements (kApexTurnGain).
Eigen::Vector3d tongue_apex_displacement(const PartControls& controls, const Eigen::Vector3d& tip_mm, const Eigen::Vector3d& body_mm);

// Anchor boxes, as fractions of the part's bounding-box extent on each side (at least kMinMargin_mm).
inline constexpr double kInnerMargin = 0.15;
inline constexpr double kOuterMargin = 0.60;
inline constexpr double kMinMargin_mm = 3.0;
// Anchors closer than this to another control are dropped (Delaunay needs distinct points).
inline constexpr double kMinControlSpacing_mm = 0.5;
// Bumped whenever the layout below changes, so that cached weights of an older layout are not reused.
inline constexpr int kLayoutVersion = 4;

struct LayoutError {
  std::string message;  // "deform: head has no landmark for tongue_tip"
};

// The rest position of a sensor's landmark vertex, or an error when the head has none (or it is invalid).
std::expected<Eigen::Vector3d, LayoutError> landmark_position(const mesh::Head& head, synth::Sensor sensor);

// The control points of a DFFD part of head.
std::expected<PartControls, LayoutError> part_controls(const mesh::Head& head, const mesh::PartMesh& part);

}  // namespace fayin::deform
