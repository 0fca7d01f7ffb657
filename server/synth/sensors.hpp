#pragma once
// The EMA sensors of the paper's Fig. 1, named by role, with the paper's labels kept as aliases.
// Head frame after correction, in mm: x anterior (+ forward), y lateral (+ speaker's left), z up.
#include <Eigen/Core>
#include <optional>
#include <span>
#include <string_view>

namespace fayin::synth {

// The seven articulatory sensors, in the order of every pose matrix's rows.
enum class Sensor : int {
  tongue_tip = 0,    // T1
  tongue_body,       // T2
  tongue_root,       // T3
  upper_lip,         // L2
  lower_lip,         // L3
  right_lip_corner,  // L1
  left_lip_corner,   // L4
};
inline constexpr int kSensorCount = 7;
inline constexpr int kAxisCount = 3;

// Reference sensors used only for head correction.
enum class ReferenceSensor : int { nose_bridge = 0, right_ear, left_ear };  // H1, H2, H3
inline constexpr int kReferenceCount = 3;

struct SensorInfo {
  std::string_view role;   // "tongue_tip"
  std::string_view label;  // the paper's label, "T1"
};

// Articulatory sensors in enum order.
std::span<const SensorInfo> articulatory_sensors();
// Reference sensors in enum order.
std::span<const SensorInfo> reference_sensors();
// An articulatory sensor by role or by label ("tongue_tip" or "T1"), or nullopt.
std::optional<Sensor> find_sensor(std::string_view role_or_label);

inline constexpr std::string_view kAxisNames[kAxisCount] = {"x", "y", "z"};

// Positions or displacements of all articulatory sensors: #sensors by 3 (x, y, z), in mm.
using Pose = Eigen::Matrix<double, kSensorCount, kAxisCount, Eigen::RowMajor>;
// Per-sensor scalars (for instance one dominance per sensor).
using PerSensor = Eigen::Matrix<double, kSensorCount, 1>;

}  // namespace fayin::synth
