#pragma once
// A speaker's articulatory model: the rest (static) pose and each phoneme's target displacement
// R_p = key - static, with the per-sensor dominance the `cm` model uses.
#include <map>
#include <string>

#include "synth/sensors.hpp"

namespace fayin::synth {

enum class Provenance { estimate, recording };

struct PhonemeTarget {
  Pose displacement_mm = Pose::Zero();      // R_p, #sensors by 3
  PerSensor dominance = PerSensor::Ones();  // cm amplitude per sensor, in (0, 1]
  Pose spread_mm = Pose::Zero();            // per-axis standard deviation over tokens (0 for estimates)
  int tokens = 0;                           // recorded tokens averaged (0 for estimates)
  double key_fraction = 0.5;                // t_pk = start + key_fraction * (end - start) for new text
  Provenance provenance = Provenance::estimate;
};

struct Speaker {
  std::string id;
  std::string name;
  Provenance provenance = Provenance::estimate;               // estimate: targets are not measurements
  std::string sources;                                        // where the targets come from, in prose
  Pose rest_mm = Pose::Zero();                                // absolute static-frame positions, head frame
  std::map<std::string, PhonemeTarget, std::less<>> targets;  // by phoneme id
};

std::string_view to_string(Provenance p);

}  // namespace fayin::synth
