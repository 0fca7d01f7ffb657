#include "ema/raw_recording.hpp"

#include <fmt/format.h>
#include <cctype>

namespace fayin::ema {

RawRecording raw_from_pos(const PosData& pos, std::string source) {
  RawRecording raw;
  raw.source = std::move(source);
  raw.sample_rate_hz = pos.sample_rate_hz;
  const std::size_t frame_bytes = static_cast<std::size_t>(pos.channels) * kPosValuesPerChannel * 4;
  raw.locate = [offset = pos.data_offset_bytes, frame_bytes](std::size_t f, std::size_t column) {
    return fmt::format("byte {}", offset + f * frame_bytes + column * 4);
  };
  const auto frames = static_cast<Eigen::Index>(pos.frame_count());
  for (int ch = 0; ch < pos.channels; ++ch) {
    RawChannel c{std::to_string(ch + 1), Eigen::Matrix<double, Eigen::Dynamic, 3>(frames, 3), {}};
    for (std::size_t a = 0; a < 3; ++a) c.column[a] = static_cast<std::size_t>(ch) * kPosValuesPerChannel + a;
    for (Eigen::Index f = 0; f < frames; ++f)
      for (int a = 0; a < 3; ++a) c.xyz(f, a) = pos.value(static_cast<std::size_t>(f), ch, a);
    raw.channels.push_back(std::move(c));
  }
  return raw;
}

RawRecording raw_from_est(const EstTrack& track, std::string source) {
  RawRecording raw;
  raw.source = std::move(source);
  raw.time_s.assign(track.times_s.begin(), track.times_s.end());
  if (track.where_is_line)
    raw.locate = [lines = track.frame_where](std::size_t f, std::size_t) { return fmt::format("line {}", lines[f]); };
  else
    raw.locate = [offsets = track.frame_where, skip = track.value_offset_bytes](std::size_t f, std::size_t column) {
      return fmt::format("byte {}", offsets[f] + skip + column * 4);
    };
  const auto frames = static_cast<Eigen::Index>(track.frame_count());
  for (std::size_t c = 0; c < track.channel_count(); ++c) {
    const std::string& full = track.channel_names[c];
    if (full == kUnusedCoil) continue;
    const std::size_t us = full.rfind('_');
    if (us == std::string::npos || us + 2 != full.size()) continue;
    const char axis_char = static_cast<char>(std::tolower(static_cast<unsigned char>(full.back())));
    if (axis_char < 'x' || axis_char > 'z') continue;
    const int axis = axis_char - 'x';
    const std::string name = full.substr(0, us);
    RawChannel* channel = nullptr;
    for (RawChannel& existing : raw.channels)
      if (existing.name == name) channel = &existing;
    if (!channel) {
      raw.channels.push_back({name, Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(frames, 3), {}});
      channel = &raw.channels.back();
    }
    channel->column[static_cast<std::size_t>(axis)] = c;
    for (Eigen::Index f = 0; f < frames; ++f) channel->xyz(f, axis) = track.value(static_cast<std::size_t>(f), c);
  }
  return raw;
}

}  // namespace fayin::ema
