#pragma once
// Edinburgh Speech Tools (EST) track files, as MOCHA-TIMIT and artk write them.
// - "EST_File Track" header: "key value" lines (DataType ascii|binary, ByteOrder 01 = little-endian /
//   10 = big-endian, NumFrames, NumChannels, EqualSpace, BreaksPresent, Channel_i NAME, and free features
//   such as "file_type 1"), ended by "EST_Header_End\n".
// - ascii frames: "time<TAB>break <TAB>v1 v2 ... vN \n"; binary frames: float32 time, float32 break (when
//   BreaksPresent), N float32 values, in the header's byte order.
// - MOCHA-TIMIT's headerless ascii variant (read_est_columns): whitespace-separated rows of time, break flag
//   and the channels in a column order the caller names; "****" names an unused coil.
#include <expected>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ema/ema_error.hpp"

namespace fayin::ema {

// A frame count or channel count above these is taken for a corrupt header.
inline constexpr long kMaxEstFrames = 10'000'000;
inline constexpr int kMaxEstChannels = 1024;
inline constexpr std::string_view kUnusedCoil = "****";

struct EstTrack {
  std::vector<std::string> channel_names;
  std::vector<float> times_s;  // one per frame
  std::vector<float> breaks;   // one per frame (1 = value present)
  std::vector<float> values;   // frames x channels
  bool equal_space = true;
  // Where each frame sits in the file, for error messages: its line (ascii) or its byte offset (binary).
  std::vector<std::size_t> frame_where;
  bool where_is_line = true;
  std::size_t value_offset_bytes = 0;                         // binary: bytes before channel 0 within a frame (time, break)
  std::vector<std::pair<std::string, std::string>> features;  // header lines fayin does not interpret, in order

  std::size_t frame_count() const { return times_s.size(); }
  std::size_t channel_count() const { return channel_names.size(); }
  float value(std::size_t frame, std::size_t channel) const { return values[frame * channel_count() + channel]; }
};

// An EST track, ascii or binary, either byte order. name is the file's name for error messages.
std::expected<EstTrack, EmaError> read_est_track(std::span<const std::byte> bytes, std::string_view name);

// MOCHA-TIMIT's ascii variant: no header, each row "time break c1 ... cN" with channel_names.size() = N.
std::expected<EstTrack, EmaError> read_est_columns(std::string_view text, std::string_view name,
                                                   std::span<const std::string> channel_names);

// The EST ascii form, as Speech Tools and artk print it (features after the channel names).
std::string est_ascii(const EstTrack& track);

}  // namespace fayin::ema
