#pragma once
// Carstens articulograph position files (.pos).
// - AG500: no header; frames of 12 channels x 7 float32 little-endian (x, y, z in mm, phi and theta in
//   degrees, rms, extra), 200 Hz.
// - AG501/AG50x: a text header whose first line is "AG50xDATA_Vnnn" and whose second line is the header's
//   length in bytes (decimal, 8 digits); then "key=value" lines (NumberOfChannels, SamplingFrequencyHz, ...).
//   The data start exactly at that byte offset: fayin seeks there and never scans for a terminator (V002
//   headers end "\n\0\x1A", V003 headers "\n\0").
#include <cstdint>
#include <expected>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ema/ema_error.hpp"

namespace fayin::ema {

inline constexpr int kPosValuesPerChannel = 7;  // x y z phi theta rms extra
inline constexpr int kAg500Channels = 12;
inline constexpr double kAg500SampleRate_hz = 200.0;
// A header longer than this is taken for a corrupt length field.
inline constexpr std::size_t kMaxPosHeaderBytes = 1 << 20;
inline constexpr int kMaxPosChannels = 64;
// Any input file (recording, labels, manifest) larger than this is refused before it is read.
inline constexpr std::uintmax_t kMaxEmaFileBytes = std::uintmax_t{1} << 30;

struct PosData {
  int channels = 0;
  double sample_rate_hz = 0;
  std::vector<std::pair<std::string, std::string>> header;  // key=value lines of an AG50x header, in order
  std::vector<float> values;                                // frames x channels x 7, as stored
  std::size_t data_offset_bytes = 0;                        // where frame 0 starts in the file (the header length; 0 for AG500)

  std::size_t frame_count() const { return channels > 0 ? values.size() / (static_cast<std::size_t>(channels) * kPosValuesPerChannel) : 0; }
  // Value v (0..6) of channel ch (0-based) in frame f.
  float value(std::size_t f, int ch, int v) const {
    return values[(f * static_cast<std::size_t>(channels) + static_cast<std::size_t>(ch)) * kPosValuesPerChannel +
                  static_cast<std::size_t>(v)];
  }
};

// name is the file's name for error messages.
std::expected<PosData, EmaError> read_ag500_pos(std::span<const std::byte> bytes, std::string_view name);
std::expected<PosData, EmaError> read_ag501_pos(std::span<const std::byte> bytes, std::string_view name);

// artk's tab-separated text export: a line of "ChN_X ChN_Y ChN_Z ChN_phi ChN_theta ChN_RMS ChN_Extra" column
// names, then one line per frame, every value with two decimals.
std::string pos_text_export(const PosData& data);

// The whole file, or an error naming it (also for a directory, a device, or a file over kMaxEmaFileBytes).
std::expected<std::vector<std::byte>, EmaError> read_file_bytes(const std::string& path);

}  // namespace fayin::ema
