#include "ema/est_track.hpp"

#include <fmt/format.h>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

namespace fayin::ema {
namespace {

constexpr std::string_view kHeaderEnd = "EST_Header_End";

std::string fail(std::string_view name, std::string_view what) { return fmt::format("ema: {}: {}", name, what); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

bool parse_float(std::string_view s, float& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

template <typename Int>
bool parse_int(std::string_view s, Int& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

// Splits on spaces and tabs.
std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// Parses ascii frame rows "time break v1 .. vN" from text (whose first row is line first_line) into track.
std::expected<void, EmaError> parse_rows(std::string_view text, int first_line, std::size_t channels, std::string_view name,
                                         EstTrack& track) {
  int line_no = first_line;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    const auto cols = tokens(line);
    if (cols.empty()) {
      ++line_no;
      continue;
    }
    if (cols.size() != channels + 2)
      return std::unexpected(EmaError{fail(name, fmt::format("line {}: expected {} columns (time, break, {} channels), got {}", line_no,
                                                             channels + 2, channels, cols.size()))});
    float t = 0, b = 0;
    if (!parse_float(cols[0], t) || !parse_float(cols[1], b))
      return std::unexpected(
          EmaError{fail(name, fmt::format("line {}: expected a time and a break flag, got \"{}\" \"{}\"", line_no, cols[0], cols[1]))});
    track.times_s.push_back(t);
    track.breaks.push_back(b);
    track.frame_where.push_back(static_cast<std::size_t>(line_no));
    for (std::size_t c = 0; c < channels; ++c) {
      float v = 0;
      if (!parse_float(cols[c + 2], v))
        return std::unexpected(
            EmaError{fail(name, fmt::format("line {}: column {}: expected a number, got \"{}\"", line_no, c + 3, cols[c + 2]))});
      track.values.push_back(v);
    }
    ++line_no;
  }
  return {};
}

float float_at(const std::byte* p, bool big_endian) {
  std::uint32_t u = 0;
  std::memcpy(&u, p, 4);
  if (big_endian != (std::endian::native == std::endian::big)) u = std::byteswap(u);
  return std::bit_cast<float>(u);
}

}  // namespace

std::expected<EstTrack, EmaError> read_est_track(std::span<const std::byte> bytes, std::string_view name) {
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (!all.starts_with("EST_File Track")) return std::unexpected(EmaError{fail(name, "line 1: expected \"EST_File Track\"")});
  EstTrack track;
  std::string data_type, byte_order = "01";
  long frames = -1;
  int channels = -1;
  bool breaks_present = true;
  std::size_t pos = 0;
  int line_no = 0;
  bool ended = false;
  std::vector<std::pair<int, std::string>> named;  // Channel_i NAME
  while (pos < all.size()) {
    const std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) break;
    const std::string_view line = trim(all.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line == kHeaderEnd) {
      ended = true;
      break;
    }
    if (line_no == 1 || line.empty()) continue;
    const std::size_t space = line.find_first_of(" \t");
    const std::string_view key = line.substr(0, space);
    const std::string_view value = space == std::string_view::npos ? std::string_view() : trim(line.substr(space + 1));
    auto bad = [&](std::string_view expected) {
      return std::unexpected(EmaError{fail(name, fmt::format("line {}: {}: expected {}, got \"{}\"", line_no, key, expected, value))});
    };
    if (key == "DataType") {
      data_type = value;
      if (data_type != "ascii" && data_type != "binary") return bad("ascii or binary");
    } else if (key == "ByteOrder") {
      byte_order = value;
      if (byte_order != "01" && byte_order != "10") return bad("01 (little-endian) or 10 (big-endian)");
    } else if (key == "NumFrames") {
      if (!parse_int(value, frames) || frames < 0 || frames > kMaxEstFrames) return bad("a frame count");
    } else if (key == "NumChannels") {
      if (!parse_int(value, channels) || channels < 0 || channels > kMaxEstChannels) return bad("a channel count");
    } else if (key == "EqualSpace") {
      track.equal_space = value == "1" || value == "true";
    } else if (key == "BreaksPresent") {
      breaks_present = value == "true" || value == "1";
    } else if (key == "NumAuxChannels" || key == "CommentChar") {
      if (key == "NumAuxChannels" && value != "0") return bad("0 (auxiliary channels are not supported)");
    } else if (key.starts_with("Channel_")) {
      int index = -1;
      if (!parse_int(key.substr(8), index) || index < 0 || index >= kMaxEstChannels) return bad("Channel_<index> NAME");
      named.emplace_back(index, std::string(value));
    } else {
      track.features.emplace_back(std::string(key), std::string(value));
    }
  }
  if (!ended) return std::unexpected(EmaError{fail(name, fmt::format("line {}: expected \"EST_Header_End\"", line_no))});
  if (frames < 0 || channels < 0) return std::unexpected(EmaError{fail(name, "header: expected NumFrames and NumChannels")});
  track.channel_names.assign(static_cast<std::size_t>(channels), "");
  for (auto& [i, n] : named) {
    if (i >= channels) return std::unexpected(EmaError{fail(name, fmt::format("header: Channel_{} beyond NumChannels {}", i, channels))});
    track.channel_names[static_cast<std::size_t>(i)] = std::move(n);
  }
  const auto nchannels = static_cast<std::size_t>(channels);
  const auto nframes = static_cast<std::size_t>(frames);
  if (data_type == "ascii") {
    auto ok = parse_rows(all.substr(pos), line_no + 1, nchannels, name, track);
    if (!ok) return std::unexpected(ok.error());
    if (track.frame_count() != nframes)
      return std::unexpected(EmaError{
          fail(name, fmt::format("line {}: expected {} frames (NumFrames), found {}", line_no + 1, nframes, track.frame_count()))});
    return track;
  }
  if (data_type != "binary") return std::unexpected(EmaError{fail(name, "header: expected DataType ascii or binary")});
  const bool big = byte_order == "10";
  const std::size_t per_frame = (breaks_present ? 2 : 1) + nchannels;
  const std::size_t expected = nframes * per_frame * 4;
  if (bytes.size() - pos != expected) {
    const std::size_t have = bytes.size() - pos;
    return std::unexpected(EmaError{fail(name, fmt::format("byte {}: expected {} bytes of data ({} frames x {} float32), got {}",
                                                           pos + std::min(have, expected), expected, nframes, per_frame, have))});
  }
  track.times_s.reserve(nframes);
  track.values.reserve(nframes * nchannels);
  const std::byte* p = bytes.data() + pos;
  track.where_is_line = false;
  track.value_offset_bytes = (breaks_present ? 2 : 1) * 4;
  for (std::size_t f = 0; f < nframes; ++f) {
    track.frame_where.push_back(pos + f * per_frame * 4);
    track.times_s.push_back(float_at(p, big));
    p += 4;
    track.breaks.push_back(breaks_present ? float_at(p, big) : 1.0f);
    if (breaks_present) p += 4;
    for (std::size_t c = 0; c < nchannels; ++c, p += 4) track.values.push_back(float_at(p, big));
  }
  return track;
}

std::expected<EstTrack, EmaError> read_est_columns(std::string_view text, std::string_view name,
                                                   std::span<const std::string> channel_names) {
  EstTrack track;
  track.channel_names.assign(channel_names.begin(), channel_names.end());
  if (text.starts_with("EST_File"))
    return std::unexpected(EmaError{fail(name, "line 1: this is an EST track with a header; use format \"est\"")});
  auto ok = parse_rows(text, 1, channel_names.size(), name, track);
  if (!ok) return std::unexpected(ok.error());
  if (track.frame_count() == 0) return std::unexpected(EmaError{fail(name, "line 1: expected frames, the file has none")});
  return track;
}

namespace {

// A frame's break flag as EST prints it, an integer (1 = value present). A binary track may hold any float there;
// one outside int's range (or NaN) is printed as read, since converting it to int is undefined (found by
// fuzz/est_fuzz.cpp).
std::string break_flag(float flag) {
  if (flag > -2147483648.0f && flag < 2147483648.0f) return std::to_string(static_cast<int>(flag));
  return fmt::format("{}", flag);
}

}  // namespace

std::string est_ascii(const EstTrack& track) {
  std::string out = "EST_File Track\nDataType ascii\n";
  out += fmt::format("NumFrames {}\nNumChannels {}\nNumAuxChannels 0\nEqualSpace {}\nBreaksPresent true\n", track.frame_count(),
                     track.channel_count(), track.equal_space ? 1 : 0);
  for (std::size_t c = 0; c < track.channel_count(); ++c) out += fmt::format("Channel_{} {}\n", c, track.channel_names[c]);
  for (const auto& [k, v] : track.features) out += fmt::format("{} {}\n", k, v);
  out += "EST_Header_End\n";
  for (std::size_t f = 0; f < track.frame_count(); ++f) {
    out += fmt::format("{:f}\t{} \t", track.times_s[f], break_flag(track.breaks[f]));
    for (std::size_t c = 0; c < track.channel_count(); ++c) out += fmt::format("{:f} ", track.value(f, c));
    out += '\n';
  }
  return out;
}

}  // namespace fayin::ema
