#include "deform/control_layout.hpp"

#include "mesh/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

namespace fayin::deform {
namespace {

using mesh::Part;
using synth::Sensor;

constexpr std::array kTongueSensors = {Sensor::tongue_tip, Sensor::tongue_body, Sensor::tongue_root};
constexpr std::array kUpperLipSensors = {Sensor::upper_lip, Sensor::right_lip_corner, Sensor::left_lip_corner};
constexpr std::array kLowerLipSensors = {Sensor::lower_lip, Sensor::right_lip_corner, Sensor::left_lip_corner};
constexpr std::array kFaceSensors = {Sensor::upper_lip, Sensor::lower_lip, Sensor::right_lip_corner, Sensor::left_lip_corner};

// The tongue carries its sensors on the midline only; copies of each sensor this far to either side (as a
// fraction of the tongue's half width) move with it, so that the whole blade rises rather than a midline
// ridge between anchored sides.
constexpr double kTongueLateralFraction = 0.55;
constexpr double kMinLateralOffset_mm = 2.0;
// An apex closer than this to the tip sensor is the sensor's own vertex (no apex control).
constexpr double kMinApexFromTip_mm = 1.5;

// The ring of anchors on the face skin around the mouth that keeps the rest of the face still: an ellipse
// around the lips' centre, this much wider than the corners and this far above and below the lips.
constexpr int kMouthRingPoints = 16;
constexpr double kMouthRingWidthFactor = 1.7;
constexpr double kMouthRingAbove_mm = 14.0;
constexpr double kMouthRingBelow_mm = 20.0;
// Beyond the ring the face must stay still, but in 3D the lips are natural neighbours of most of a closed
// face shell: so face vertices farther than this from the mouth's centre become anchors themselves, one per
// cell of this size (the first vertex of each cell, in vertex order, so the layout is deterministic).
constexpr double kStillFaceRadius_mm = 45.0;
constexpr double kStillFaceSpacing_mm = 12.0;
constexpr double kChinDepth_mm = 50.0;
constexpr double kLipEdgeBand_mm = 2.0;
constexpr double kLipEdgeCornerShare = 0.5;

struct Builder {
  PartControls controls;
  std::vector<Eigen::Vector3d> points;

  bool far_from_all(const Eigen::Vector3d& p) const {
    return std::ranges::all_of(points, [&](const Eigen::Vector3d& q) { return (p - q).norm() >= kMinControlSpacing_mm; });
  }
  void add(const Eigen::Vector3d& p, Rig rig, int sensor) {
    points.push_back(p);
    controls.rig.push_back(rig);
    controls.sensor.push_back(sensor);
  }
  void add_anchor(const Eigen::Vector3d& p, Rig rig) {
    if (far_from_all(p)) add(p, rig, -1);
  }
  PartControls finish() {
    controls.rest_mm.resize(static_cast<Eigen::Index>(points.size()), 3);
    for (std::size_t i = 0; i < points.size(); ++i) controls.rest_mm.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
    return std::move(controls);
  }
};

// How an anchor of a part's boxes moves: the lower lip's all ride on the jaw, the tongue's below its floor.
struct BoxRig {
  Rig rig = Rig::fixed;
  double jaw_below_z_mm = -std::numeric_limits<double>::infinity();  // anchors lower than this ride on the jaw
  Rig operator()(const Eigen::Vector3d& p) const { return p.z() < jaw_below_z_mm ? Rig::jaw : rig; }
};

// The 3x3x3 grid of a box without its centre (corners, edge midpoints, face centres).
void add_box_grid(Builder& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const BoxRig& rig) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        if (i == 1 && j == 1 && k == 1) continue;
        const Eigen::Vector3d t(0.5 * i, 0.5 * j, 0.5 * k);
        const Eigen::Vector3d p = lo + t.cwiseProduct(hi - lo);
        b.add_anchor(p, rig(p));
      }
}

void add_box_corners(Builder& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const BoxRig& rig) {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    b.add_anchor(p, rig(p));
  }
}

Eigen::Vector3d margin(const Eigen::Vector3d& extent, double fraction) {
  return (extent * fraction).cwiseMax(Eigen::Vector3d::Constant(kMinMargin_mm));
}

}  // namespace

Eigen::Vector3d tongue_apex_displacement(const PartControls& controls, const Eigen::Vector3d& tip_mm, const Eigen::Vector3d& body_mm) {
  const Eigen::Vector3d& rest = controls.blade_rest_mm;
  const Eigen::Vector3d now = rest + tip_mm - body_mm;
  double turn = std::atan2(now.z(), now.x()) - std::atan2(rest.z(), rest.x());
  if (turn > std::numbers::pi) turn -= 2.0 * std::numbers::pi;
  if (turn < -std::numbers::pi) turn += 2.0 * std::numbers::pi;
  // Never down past its rest direction: at rest the apex already lies against the lower incisors.
  turn = std::clamp(kApexTurnGain * turn, 0.0, kApexMaxTurn_rad);
  const Eigen::Vector3d& d = controls.apex_from_tip_mm;
  const double c = std::cos(turn), s = std::sin(turn);
  const Eigen::Vector3d turned(c * d.x() - s * d.z(), d.y(), s * d.x() + c * d.z());
  return tip_mm + turned - d;
}

std::string_view part_name(Part part) { return mesh::part_infos()[static_cast<std::size_t>(part)].name; }

Motion part_motion(Part part) {
  switch (part) {
    case Part::face:
    case Part::upper_lip:
    case Part::lower_lip:
    case Part::tongue: return Motion::dffd;
    case Part::upper_teeth:
    case Part::hard_palate: return Motion::fixed;
    case Part::lower_teeth:
    case Part::lower_gum:
    case Part::jaw: return Motion::jaw;
    case Part::velum: return Motion::velum;
  }
  return Motion::fixed;
}

std::span<const Sensor> driving_sensors(Part part) {
  switch (part) {
    case Part::tongue: return kTongueSensors;
    case Part::upper_lip: return kUpperLipSensors;
    case Part::lower_lip: return kLowerLipSensors;
    case Part::face: return kFaceSensors;
    default: return {};
  }
}

std::expected<Eigen::Vector3d, LayoutError> landmark_position(const mesh::Head& head, Sensor sensor) {
  const std::string_view role = synth::articulatory_sensors()[static_cast<std::size_t>(sensor)].role;
  for (const mesh::Landmark& l : head.landmarks) {
    if (l.sensor != sensor) continue;
    const mesh::PartMesh* part = head.find(l.part);
    if (part == nullptr || l.vertex < 0 || l.vertex >= part->vertices_mm.rows())
      return std::unexpected(LayoutError{"deform: landmark of " + std::string(role) + " names no vertex of the head"});
    return part->vertices_mm.row(l.vertex).transpose();
  }
  return std::unexpected(LayoutError{"deform: head has no landmark for " + std::string(role)});
}

std::expected<PartControls, LayoutError> part_controls(const mesh::Head& head, const mesh::PartMesh& part) {
  if (part_motion(part.part) != Motion::dffd) return std::unexpected(LayoutError{"deform: part is not deformed by DFFD"});
  if (part.vertices_mm.rows() == 0) return std::unexpected(LayoutError{"deform: part has no vertices"});
  Builder b;
  b.controls.part = part.part;

  Eigen::Vector3d lo = part.vertices_mm.colwise().minCoeff().transpose();
  Eigen::Vector3d hi = part.vertices_mm.colwise().maxCoeff().transpose();
  for (Sensor s : driving_sensors(part.part)) {
    auto p = landmark_position(head, s);
    if (!p) return std::unexpected(p.error());
    if (!b.far_from_all(*p))
      return std::unexpected(LayoutError{"deform: two landmarks of the " + std::string(part_name(part.part)) + " coincide"});
    b.add(*p, Rig::sensor, static_cast<int>(s));
    lo = lo.cwiseMin(*p);
    hi = hi.cwiseMax(*p);
  }
  if (part.part == Part::tongue) {
    // The apex: the most anterior vertex, when it is clear of the sensors (a head whose tip sensor is on its
    // apex has no separate apex to move).
    Eigen::Index front = 0;
    part.vertices_mm.col(0).maxCoeff(&front);
    const Eigen::Vector3d apex = part.vertices_mm.row(front).transpose();
    const Eigen::Vector3d tip = b.points[0], body = b.points[1];
    if ((apex - tip).norm() >= kMinApexFromTip_mm && b.far_from_all(apex)) {
      b.controls.apex_from_tip_mm = apex - tip;
      b.controls.blade_rest_mm = tip - body;
      b.add(apex, Rig::apex, -1);
    }
    const double offset = kTongueLateralFraction * 0.5 * (hi.y() - lo.y());
    if (offset >= kMinLateralOffset_mm) {
      for (std::size_t i = 0, n = b.points.size(); i < n; ++i)
        if (b.controls.rig[i] == Rig::sensor)
          for (double side : {-1.0, 1.0}) {
            const Eigen::Vector3d p = b.points[i] + Eigen::Vector3d(0, side * offset, 0);
            if (b.far_from_all(p)) b.add(p, Rig::sensor, b.controls.sensor[i]);
          }
    }
  }
  if (part.part == Part::upper_lip || part.part == Part::lower_lip) {
    // The lip's edge, where it meets the other lip, moves with the lip's sensor: at the midline and halfway to
    // each corner, the edge's lowest (upper lip) or highest (lower lip) vertex within kLipEdgeBand_mm of that
    // line. The sensor sits on the vermilion, millimetres from the edge; without these the box anchors between
    // them, fixed or riding on the jaw, held the edge back: the lips parted by 7.4 mm for /a/ where their sensors
    // parted by 9.8, and a labial closure left them 2 mm apart. Halfway to the corners the edge moves as the
    // midline does (an elliptic opening would move it 0.87 as far), the corners by their own sensors.
    const Eigen::Vector3d mid = b.points[0], right = b.points[1], left = b.points[2];
    const double sign = part.part == Part::upper_lip ? -1.0 : 1.0;  // towards the other lip
    for (const double y :
         {mid.y(), mid.y() + kLipEdgeCornerShare * (right.y() - mid.y()), mid.y() + kLipEdgeCornerShare * (left.y() - mid.y())}) {
      Eigen::Index edge = -1;
      for (Eigen::Index v = 0; v < part.vertices_mm.rows(); ++v) {
        if (std::abs(part.vertices_mm(v, 1) - y) > kLipEdgeBand_mm) continue;
        if (edge < 0 || sign * part.vertices_mm(v, 2) > sign * part.vertices_mm(edge, 2)) edge = v;
      }
      if (edge < 0) continue;
      const Eigen::Vector3d p = part.vertices_mm.row(edge).transpose();
      if (b.far_from_all(p)) b.add(p, Rig::sensor, b.controls.sensor[0]);
    }
  }
  b.controls.sensor_controls = b.points.size();

  // The lower lip rides on the jaw: its anchors move with the jaw, its sensors add the lip's own motion.
  // The tongue's floor (the anchors below its lowest vertex) rides on the jaw too, so that opening the jaw
  // carries the tongue's underside with the lower teeth instead of sweeping the teeth into it.
  BoxRig box_rig;
  box_rig.rig = part.part == Part::lower_lip ? Rig::jaw : Rig::fixed;
  if (part.part == Part::tongue) box_rig.jaw_below_z_mm = part.vertices_mm.col(2).minCoeff();
  if (part.part == Part::face) {
    auto upper = landmark_position(head, Sensor::upper_lip);
    auto lower = landmark_position(head, Sensor::lower_lip);
    auto right = landmark_position(head, Sensor::right_lip_corner);
    auto left = landmark_position(head, Sensor::left_lip_corner);
    const Eigen::Vector3d centre = 0.25 * (*upper + *lower + *right + *left);
    const double half_width = kMouthRingWidthFactor * 0.5 * (*left - *right).norm();
    const double above = upper->z() - centre.z() + kMouthRingAbove_mm;
    const double below = centre.z() - lower->z() + kMouthRingBelow_mm;
    for (int i = 0; i < kMouthRingPoints; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / kMouthRingPoints;
      const double dz = std::sin(phi) * (std::sin(phi) > 0 ? above : below);
      const Eigen::Vector3d target = centre + Eigen::Vector3d(0, half_width * std::cos(phi), dz);
      const Eigen::Vector3d on_skin = part.vertices_mm.row(mesh::nearest_vertex(part.vertices_mm, target)).transpose();
      // The chin below the lower lip follows the jaw, the rest of the ring stays.
      b.add_anchor(on_skin, on_skin.z() < lower->z() ? Rig::jaw : Rig::fixed);
    }
    std::set<std::array<long, 3>> taken;
    for (Eigen::Index v = 0; v < part.vertices_mm.rows(); ++v) {
      const Eigen::Vector3d p = part.vertices_mm.row(v).transpose();
      if ((p - centre).norm() < kStillFaceRadius_mm) continue;
      const std::array<long, 3> cell = {std::lround(std::floor(p.x() / kStillFaceSpacing_mm)),
                                        std::lround(std::floor(p.y() / kStillFaceSpacing_mm)),
                                        std::lround(std::floor(p.z() / kStillFaceSpacing_mm))};
      if (!taken.insert(cell).second) continue;
      // The chin's skin rides on the jaw; the neck, cheeks and the rest of the head stay.
      const bool chin = p.z() < lower->z() && p.z() > lower->z() - kChinDepth_mm && p.x() > centre.x() - kChinDepth_mm;
      b.add_anchor(p, chin ? Rig::jaw : Rig::fixed);
    }
  }
  const Eigen::Vector3d extent = hi - lo;
  add_box_grid(b, lo - margin(extent, kInnerMargin), hi + margin(extent, kInnerMargin), box_rig);
  add_box_corners(b, lo - margin(extent, kOuterMargin), hi + margin(extent, kOuterMargin), box_rig);
  return b.finish();
}

}  // namespace fayin::deform
