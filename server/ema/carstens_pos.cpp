#include "ema/carstens_pos.hpp"

#include <fmt/format.h>
#include <bit>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fayin::ema {
namespace {

constexpr std::size_t kFloatBytes = 4;

std::string fail(std::string_view name, std::string_view what) { return fmt::format("ema: {}: {}", name, what); }

float float_le(const std::byte* p) {
  std::uint32_t u = 0;
  std::memcpy(&u, p, kFloatBytes);
  if constexpr (std::endian::native == std::endian::big) u = std::byteswap(u);
  return std::bit_cast<float>(u);
}

// Reads frames of channels x 7 float32 LE starting at offset; the data must be whole frames.
std::expected<std::vector<float>, EmaError> read_frames(std::span<const std::byte> bytes, std::size_t offset, int channels,
                                                        std::string_view name) {
  const std::size_t frame_bytes = static_cast<std::size_t>(channels) * kPosValuesPerChannel * kFloatBytes;
  const std::size_t data = bytes.size() - offset;
  if (data % frame_bytes != 0) {
    const std::size_t whole = data / frame_bytes;
    return std::unexpected(
        EmaError{fail(name, fmt::format("byte {}: truncated frame {} (expected {} bytes of {} "
                                        "channels x 7 float32, {} left)",
                                        offset + whole * frame_bytes, whole, frame_bytes, channels, data - whole * frame_bytes))});
  }
  std::vector<float> values(data / kFloatBytes);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = float_le(bytes.data() + offset + i * kFloatBytes);
  return values;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\0' || s.back() == '\x1a')) s.remove_suffix(1);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  return s;
}

}  // namespace

std::expected<std::vector<std::byte>, EmaError> read_file_bytes(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return std::unexpected(EmaError{"ema: " + path + ": cannot open"});
  if (!std::filesystem::is_regular_file(status))
    return std::unexpected(EmaError{"ema: " + path + ": not a regular file (expected a file, got a directory or device)"});
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return std::unexpected(EmaError{"ema: " + path + ": cannot open"});
  if (size > kMaxEmaFileBytes)
    return std::unexpected(EmaError{fmt::format("ema: {}: {} bytes, over the {} byte limit", path, size, kMaxEmaFileBytes)});
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected(EmaError{"ema: " + path + ": cannot open"});
  std::vector<std::byte> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (!in) return std::unexpected(EmaError{"ema: " + path + ": read failed"});
  return bytes;
}

std::expected<PosData, EmaError> read_ag500_pos(std::span<const std::byte> bytes, std::string_view name) {
  if (bytes.empty()) return std::unexpected(EmaError{fail(name, "byte 0: empty file (expected AG500 frames)")});
  PosData data;
  data.channels = kAg500Channels;
  data.sample_rate_hz = kAg500SampleRate_hz;
  auto values = read_frames(bytes, 0, kAg500Channels, name);
  if (!values) return std::unexpected(values.error());
  data.values = std::move(*values);
  return data;
}

std::expected<PosData, EmaError> read_ag501_pos(std::span<const std::byte> bytes, std::string_view name) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), std::min(bytes.size(), kMaxPosHeaderBytes));
  const std::size_t first_end = text.find('\n');
  if (first_end == std::string_view::npos || !text.starts_with("AG50xDATA_V"))
    return std::unexpected(EmaError{fail(name, "byte 0: expected an AG50x header line \"AG50xDATA_Vnnn\"")});
  const std::size_t second_end = text.find('\n', first_end + 1);
  const std::string_view length_field =
      second_end == std::string_view::npos ? std::string_view() : trim(text.substr(first_end + 1, second_end - first_end - 1));
  std::size_t header_bytes = 0;
  const auto [ptr, ec] = std::from_chars(length_field.data(), length_field.data() + length_field.size(), header_bytes);
  if (length_field.empty() || ec != std::errc() || ptr != length_field.data() + length_field.size())
    return std::unexpected(EmaError{
        fail(name, fmt::format("line 2 (byte {}): expected the header length in bytes, got \"{}\"", first_end + 1, length_field))});
  if (header_bytes > bytes.size() || header_bytes > kMaxPosHeaderBytes || header_bytes <= second_end)
    return std::unexpected(
        EmaError{fail(name, fmt::format("line 2: header length {} outside the file ({} bytes)", header_bytes, bytes.size()))});
  PosData data;
  // key=value lines between line 2 and the header's end.
  std::string_view rest = text.substr(second_end + 1, header_bytes - second_end - 1);
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    const std::string_view raw = trim(rest.substr(0, end));
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    const std::size_t eq = raw.find('=');
    if (eq != std::string_view::npos) data.header.emplace_back(std::string(raw.substr(0, eq)), std::string(raw.substr(eq + 1)));
  }
  auto field = [&](std::string_view key) -> std::string_view {
    for (const auto& [k, v] : data.header)
      if (k == key) return v;
    return {};
  };
  const std::string_view channels = field("NumberOfChannels");
  const auto [channels_end, cec] = std::from_chars(channels.data(), channels.data() + channels.size(), data.channels);
  if (channels.empty() || cec != std::errc() || channels_end != channels.data() + channels.size() || data.channels < 1 ||
      data.channels > kMaxPosChannels)
    return std::unexpected(
        EmaError{fail(name, fmt::format("header: expected NumberOfChannels=1..{}, got \"{}\"", kMaxPosChannels, channels))});
  const std::string rate(field("SamplingFrequencyHz"));
  char* rate_end = nullptr;
  data.sample_rate_hz = rate.empty() ? 0.0 : std::strtod(rate.c_str(), &rate_end);
  if (rate.empty() || rate_end != rate.c_str() + rate.size() || !(data.sample_rate_hz > 0.0))
    return std::unexpected(EmaError{fail(name, "header: expected SamplingFrequencyHz=<positive number>, got \"" + rate + "\"")});
  auto values = read_frames(bytes, header_bytes, data.channels, name);
  if (!values) return std::unexpected(values.error());
  data.values = std::move(*values);
  data.data_offset_bytes = header_bytes;
  return data;
}

std::string pos_text_export(const PosData& data) {
  static constexpr const char* kColumns[kPosValuesPerChannel] = {"X", "Y", "Z", "phi", "theta", "RMS", "Extra"};
  std::string out;
  for (int ch = 0; ch < data.channels; ++ch) {
    for (int v = 0; v < kPosValuesPerChannel; ++v) out += fmt::format("{}Ch{}_{}", ch + v == 0 ? "" : "\t", ch + 1, kColumns[v]);
  }
  out += '\n';
  for (std::size_t f = 0; f < data.frame_count(); ++f) {
    for (int ch = 0; ch < data.channels; ++ch) {
      for (int v = 0; v < kPosValuesPerChannel; ++v) out += fmt::format("{}{:.2f}", ch + v == 0 ? "" : "\t", data.value(f, ch, v));
    }
    out += '\n';
  }
  return out;
}

}  // namespace fayin::ema
