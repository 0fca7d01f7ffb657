#pragma once
// A recording as a reader delivers it, before the manifest is applied: named channels of (x, y, z) in the
// file's own units and axes, a sample rate, optional per-frame times and any labels stored inside the file.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "ema/carstens_pos.hpp"
#include "ema/est_track.hpp"
#include "ema/labels.hpp"

namespace fayin::ema {

struct RawChannel {
  std::string name;                              // "3" (AG50x socket), "tt" (EST), "TT" (MVIEW)
  Eigen::Matrix<double, Eigen::Dynamic, 3> xyz;  // #frames by 3, file units and axes; absent axes are 0
  std::array<std::size_t, 3> column{};           // per axis, the value's index in the reader's frame layout
};

struct RawRecording {
  std::string source;          // the file it came from
  double sample_rate_hz = 0;   // 0 when the file does not say (then the manifest must)
  std::vector<double> time_s;  // per frame when the file has a time column, else empty
  std::vector<RawChannel> channels;
  std::vector<Segment> phones;  // labels inside the file (MVIEW PHONES), else empty
  std::vector<Segment> words;   // MVIEW WORDS
  // Where frame f's value `column` sits in the file ("byte 412", "line 7"), for error messages.
  std::function<std::string(std::size_t frame, std::size_t column)> locate;

  std::size_t frame_count() const { return channels.empty() ? 0 : static_cast<std::size_t>(channels.front().xyz.rows()); }
  const RawChannel* find(std::string_view name) const {
    for (const RawChannel& c : channels)
      if (c.name == name) return &c;
    return nullptr;
  }
};

// AG50x sockets become channels "1".."N" (x, y, z = the first three values).
RawRecording raw_from_pos(const PosData& pos, std::string source);
// EST channels named NAME_x / NAME_y / NAME_z (any case) become channel NAME; other channels (angles, rms)
// and unused coils ("****") are dropped. Times come from the track.
RawRecording raw_from_est(const EstTrack& track, std::string source);

}  // namespace fayin::ema
