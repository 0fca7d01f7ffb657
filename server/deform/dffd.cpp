#include "deform/dffd.hpp"

#include "deform/jaw.hpp"

namespace fayin::deform {
namespace {

// out = rest + row r of W · ΔP for the rows of a compressed row-major W (entries [outer[r], outer[r + 1])),
// dp the #C by 3 displacements row-major: the one kernel of apply_dffd and apply_drive.
inline void add_weighted_row(const int* outer, const int* inner, const double* value, const double* dp, std::size_t r, const double* rest,
                             double* out) {
  double x = 0, y = 0, z = 0;
  for (int k = outer[r]; k < outer[r + 1]; ++k) {
    const double w = value[k];
    const double* d = dp + 3 * inner[k];
    x += w * d[0];
    y += w * d[1];
    z += w * d[2];
  }
  out[0] = rest[0] + x;
  out[1] = rest[1] + y;
  out[2] = rest[2] + z;
}

}  // namespace

void apply_dffd(const Weights& weights, const Points& rest_mm, const Points& control_displacement_mm, Points& out_mm) {
  const auto rows = static_cast<Eigen::Index>(weights.rows());
  out_mm.resize(rows, 3);
  const int* outer = weights.outerIndexPtr();
  const int* inner = weights.innerIndexPtr();
  const double* value = weights.valuePtr();
  const double* rest = rest_mm.data();
  const double* dp = control_displacement_mm.data();
  double* out = out_mm.data();
  // Compressed storage (makeCompressed) is assumed: row r's entries are [outer[r], outer[r + 1]).
  for (Eigen::Index r = 0; r < rows; ++r) add_weighted_row(outer, inner, value, dp, static_cast<std::size_t>(r), rest + 3 * r, out + 3 * r);
}

DriveWeights drive_weights(const Weights& weights, const PartControls& controls) {
  DriveWeights d;
  std::vector<int> column_of(controls.rig.size(), -1);
  for (std::size_t c = 0; c < controls.rig.size(); ++c) {
    if (controls.rig[c] == Rig::fixed) continue;
    column_of[c] = static_cast<int>(d.controls.size());
    d.controls.push_back(static_cast<int>(c));
  }
  std::vector<Eigen::Triplet<double, int>> triplets;
  for (int r = 0; r < weights.outerSize(); ++r) {
    bool moves = false;
    for (Weights::InnerIterator it(weights, r); it; ++it) {
      const int c = column_of[static_cast<std::size_t>(it.col())];
      if (c < 0) continue;
      triplets.emplace_back(static_cast<int>(d.rows.size()), c, it.value());
      moves = true;
    }
    if (moves) d.rows.push_back(r);
  }
  d.weights.resize(static_cast<int>(d.rows.size()), static_cast<int>(d.controls.size()));
  d.weights.setFromTriplets(triplets.begin(), triplets.end());
  d.weights.makeCompressed();
  return d;
}

void apply_drive(const DriveWeights& drive, const Points& rest_mm, const Points& control_displacement_mm, Points& out_mm) {
  thread_local std::vector<double> dp;
  dp.resize(3 * drive.controls.size());
  for (std::size_t c = 0; c < drive.controls.size(); ++c)
    for (int a = 0; a < 3; ++a) dp[3 * c + static_cast<std::size_t>(a)] = control_displacement_mm(drive.controls[c], a);
  const int* outer = drive.weights.outerIndexPtr();
  const int* inner = drive.weights.innerIndexPtr();
  const double* value = drive.weights.valuePtr();
  const double* rest = rest_mm.data();
  double* out = out_mm.data();
  const std::size_t n = drive.rows.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = 3 * static_cast<std::size_t>(drive.rows[k]);
    add_weighted_row(outer, inner, value, dp.data(), k, rest + r, out + r);
  }
}

void control_displacements(const PartControls& controls, const synth::Pose& sensor_displacement_mm, const Eigen::Matrix3d& jaw_rotation,
                           const Eigen::Vector3d& jaw_hinge_mm, Points& out_mm) {
  const Eigen::Index n = controls.rest_mm.rows();
  out_mm.setZero(n, 3);
  const Eigen::Matrix3d delta = jaw_rotation - Eigen::Matrix3d::Identity();
  const Eigen::RowVector3d hinge = jaw_hinge_mm.transpose();
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    switch (controls.rig[k]) {
      case Rig::sensor: out_mm.row(i) = sensor_displacement_mm.row(controls.sensor[k]); break;
      case Rig::fixed: break;
      case Rig::jaw: out_mm.row(i) = rotation_displacement(delta, hinge, controls.rest_mm.row(i)); break;
      case Rig::apex:
        out_mm.row(i) =
            tongue_apex_displacement(controls, sensor_displacement_mm.row(static_cast<int>(synth::Sensor::tongue_tip)).transpose(),
                                     sensor_displacement_mm.row(static_cast<int>(synth::Sensor::tongue_body)).transpose())
                .transpose();
        break;
    }
  }
}

}  // namespace fayin::deform
