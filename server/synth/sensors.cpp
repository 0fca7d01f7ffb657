#include "synth/sensors.hpp"

#include <array>

namespace fayin::synth {
namespace {

constexpr std::array<SensorInfo, kSensorCount> kArticulatory = {{
    {"tongue_tip", "T1"},
    {"tongue_body", "T2"},
    {"tongue_root", "T3"},
    {"upper_lip", "L2"},
    {"lower_lip", "L3"},
    {"right_lip_corner", "L1"},
    {"left_lip_corner", "L4"},
}};

constexpr std::array<SensorInfo, kReferenceCount> kReference = {{
    {"nose_bridge", "H1"},
    {"right_ear", "H2"},
    {"left_ear", "H3"},
}};

}  // namespace

std::span<const SensorInfo> articulatory_sensors() { return kArticulatory; }
std::span<const SensorInfo> reference_sensors() { return kReference; }

std::optional<Sensor> find_sensor(std::string_view role_or_label) {
  for (int i = 0; i < kSensorCount; ++i) {
    if (kArticulatory[i].role == role_or_label || kArticulatory[i].label == role_or_label) return static_cast<Sensor>(i);
  }
  return std::nullopt;
}

}  // namespace fayin::synth
