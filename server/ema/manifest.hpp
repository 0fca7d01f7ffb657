#pragma once
// A recording-session manifest (JSON): what the files are and how their channels map to fayin's sensors.
//
//   {
//     "format": "ag500-pos" | "ag501-pos" | "est" | "mocha-ascii" | "mview-mat",
//     "sample_rate_hz": 200,            // required when the file does not say (ag500-pos, mocha-ascii)
//     "units": "mm" | "cm" | "0.01mm",
//     "frame_time": "start" | "center" | "column",   // t_i = i/fs, (i + 0.5)/fs, or the file's time column
//     "head_corrected": false,          // true: the data are already in a head frame (no references needed)
//     "axes": ["x", "y", "z"],          // fayin's x (anterior), y (left), z (up) from the file's axes:
//                                       // "x" | "-x" | "y" | "-y" | "z" | "-z" | "0" (absent, e.g. 2-D data)
//     "columns": ["ui_x", ...],         // mocha-ascii only: the channel columns after time and break
//     "channels": {"8": "tongue_tip", "1": "H1", "tt": "T1"},  // file channel -> sensor role or paper label
//     "labels": {"format": "mocha-lab", "suffix": ".lab", "tier": "", "pair_names": []},  // mview-mat: "embedded"
//     "silence": ["sil", "sp", "breath"],
//     "static_interval_s": [0.05, 0.25], // optional; default: the longest silence before the first phone
//     "phone_set": "arpabet"            // what the labels are; default "mandarin"
//   }
//
// The paper's AG500 layout is the built-in default (default_manifest()).
#include <array>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ema/ema_error.hpp"
#include "ema/labels.hpp"
#include "synth/sensors.hpp"

namespace fayin::ema {

enum class FileFormat { ag500_pos, ag501_pos, est, mocha_ascii, mview_mat };
enum class FrameTime { start, center, column };

// Where fayin's axis comes from: index into the file's (x, y, z), a sign, or absent.
struct AxisSource {
  int axis = 0;       // 0, 1, 2
  double sign = 1.0;  // +1, -1, or 0 (absent)
};

struct Manifest {
  FileFormat format = FileFormat::ag500_pos;
  double sample_rate_hz = 0;  // 0 = from the file
  double scale_to_mm = 1.0;
  FrameTime frame_time = FrameTime::start;
  bool head_corrected = false;
  std::array<AxisSource, 3> axes{{{0, 1.0}, {1, 1.0}, {2, 1.0}}};
  std::vector<std::string> columns;
  // File channel name -> articulatory sensor or reference sensor.
  std::array<std::string, synth::kSensorCount> articulatory_channel;  // "" = not recorded
  std::array<std::string, synth::kReferenceCount> reference_channel;
  bool embedded_labels = false;
  LabelFormat label_format = LabelFormat::mocha_lab;
  std::string label_suffix = ".lab";
  std::string label_tier;
  std::vector<std::string> pair_names;
  std::vector<std::string> silence = {"sil", "sp", "breath", "pau", "#", "h#", "spn", ""};
  std::optional<std::array<double, 2>> static_interval_s;
  std::string description;
  std::string phone_set = "mandarin";  // what the labels are: "mandarin" (pinyin phonemes), "arpabet", "mocha" ...

  bool is_silence(std::string_view label) const;
};

// Limits on a manifest file.
inline constexpr std::size_t kMaxManifestBytes = 1 << 20;
inline constexpr int kMaxManifestDepth = 8;

// The paper's 10-sensor AG500 layout: channels 1-3 = H1-H3, 4-7 = L1-L4, 8-10 = T1-T3; 200 Hz, mm, not
// head-corrected.
Manifest default_manifest();

// name names the manifest in errors.
std::expected<Manifest, EmaError> parse_manifest(std::string_view json_text, std::string_view name);

std::string_view to_string(FileFormat f);

}  // namespace fayin::ema
