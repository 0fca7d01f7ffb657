#include "deform/jaw.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "deform/control_layout.hpp"
#include "deform/phoneme_rule.hpp"
#include "embedded.hpp"
#include "synth/speaker_table.hpp"

namespace fayin::deform {

JawRig jaw_rig(const mesh::Head& head) {
  JawRig rig;
  rig.hinge_mm = head.jaw_hinge_mm;
  rig.axis = head.jaw_axis.norm() > 0 ? head.jaw_axis.normalized() : Eigen::Vector3d::UnitY();
  const mesh::PartMesh* part = head.find(mesh::Part::lower_teeth);
  if (part == nullptr || part->vertices_mm.rows() == 0) part = head.find(mesh::Part::jaw);
  if (part != nullptr && part->vertices_mm.rows() > 0) {
    Eigen::Index front = 0;
    part->vertices_mm.col(0).maxCoeff(&front);
    rig.incisor_mm = part->vertices_mm.row(front).transpose();
  } else if (auto lip = landmark_position(head, synth::Sensor::lower_lip)) {
    rig.incisor_mm = *lip;
  }
  return rig;
}

namespace {

// jaw.tsv's rows: "#" comments, a "phoneme\tjaw_drop_mm" header, then one vowel per line, read as targets.tsv is
// (synth/speaker_table.hpp). The file is compiled in and checked by derive_targets.py --check, so a malformed row
// is a build's fault: it throws.
std::map<std::string, double, std::less<>> read_jaw_table() {
  std::string_view text;
  for (const EmbeddedFile& f : default_speaker_files())
    if (f.name == "jaw.tsv") text = f.bytes;
  std::map<std::string, double, std::less<>> rows;
  for (const std::string_view line : synth::split_table_fields(text, '\n')) {
    if (line.empty() || line.front() == '#' || line.starts_with("phoneme\t")) continue;
    const auto bad_row = [&] { return std::logic_error("jaw.tsv: bad row \"" + std::string(line) + "\""); };
    const std::vector<std::string_view> fields = synth::split_table_fields(line, '\t');
    if (fields.size() != 2) throw bad_row();
    const auto drop = synth::parse_table_number(fields[1]);
    if (!drop || !(*drop >= 0)) throw bad_row();
    rows.emplace(std::string(fields[0]), *drop);
  }
  return rows;
}

}  // namespace

double vowel_jaw_drop_mm(std::string_view phoneme) {
  static const std::map<std::string, double, std::less<>> table = read_jaw_table();
  const auto it = table.find(phoneme);
  return it == table.end() ? 0.0 : it->second;
}

double jaw_floor_mm(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params) {
  return std::max(0.0, blend_phoneme_rule(timeline, t_s, vowel_jaw_drop_mm, 0.0, params));
}

double jaw_angle_rad(const JawRig& rig, double lower_lip_dz_mm, double floor_mm) {
  const double lip = kJawShare * lower_lip_dz_mm;
  const double d = std::clamp(floor_mm > 0.0 ? std::min(lip, -floor_mm) : lip, -kMaxJawDrop_mm, kMaxJawRise_mm);
  if (d == 0.0) return 0.0;
  // Rodrigues: the incisor's vertical displacement is A (cos t - 1) + B sin t, with r = incisor - hinge.
  const Eigen::Vector3d r = rig.incisor_mm - rig.hinge_mm;
  const Eigen::Vector3d& a = rig.axis;
  const double A = r.z() - a.z() * a.dot(r);
  const double B = a.cross(r).z();
  const double C = std::hypot(A, B);
  if (!(C > 0)) return 0.0;  // the incisor is on the axis: no angle moves it
  const double phi = std::atan2(B, A);
  const double spread = std::acos(std::clamp((d + A) / C, -1.0, 1.0));
  auto wrap = [](double t) { return std::remainder(t, 2.0 * std::numbers::pi); };
  const double t1 = wrap(phi + spread);
  const double t2 = wrap(phi - spread);
  return std::abs(t1) < std::abs(t2) ? t1 : t2;
}

Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
}

void add_rotation(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& hinge_mm, const Eigen::Ref<const Points>& rest_mm,
                  Eigen::Ref<Points> inout_mm) {
  const Eigen::Matrix3d delta = rotation - Eigen::Matrix3d::Identity();
  if (delta.isZero(0.0)) return;
  const Eigen::RowVector3d h = hinge_mm.transpose();
  for (Eigen::Index i = 0; i < rest_mm.rows(); ++i) inout_mm.row(i) += rotation_displacement(delta, h, rest_mm.row(i));
}

}  // namespace fayin::deform
