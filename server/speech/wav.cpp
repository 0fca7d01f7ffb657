#include "speech/wav.hpp"

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>

namespace fayin::speech {
namespace {

constexpr std::uint16_t kPcmFormat = 1;
constexpr std::uint16_t kChannels = 1;
constexpr std::uint16_t kBitsPerSample = 16;
constexpr std::uint16_t kBlockAlignBytes = kChannels * kBitsPerSample / 8;
constexpr std::size_t kRiffHeaderBytes = 12;        // "RIFF" size "WAVE"
constexpr std::size_t kChunkHeaderBytes = 8;        // id, size
constexpr std::uint32_t kPcmFmtBytes = 16;          // the fmt chunk of plain PCM
constexpr std::uint32_t kPcmFmtExtendedBytes = 18;  // the same with an empty cbSize field

void put_u16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>(v >> 8));
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<char>((v >> shift) & 0xff));
}

std::uint16_t get_u16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | static_cast<unsigned char>(b[at + 1]) << 8);
}

std::uint32_t get_u32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(b[at + i])} << (8 * i);
  return v;
}

std::string quoted_id(std::string_view b, std::size_t at) {
  std::string id = "\"";
  for (char c : b.substr(at, 4)) {
    const bool printable = c >= 0x20 && c < 0x7f;
    id += printable ? c : '?';
  }
  return id + "\"";
}

std::unexpected<std::string> fail(std::string_view name, std::size_t offset, const std::string& what) {
  return std::unexpected("wav: " + std::string(name) + ": byte " + std::to_string(offset) + ": " + what);
}

std::string expected_found(std::string_view what, long long expected, long long found) {
  return "expected " + std::string(what) + " " + std::to_string(expected) + ", found " + std::to_string(found);
}

// Checks the 16 (or 18) bytes of a fmt chunk whose body starts at `at`; returns the sample rate.
std::expected<int, std::string> parse_fmt(std::string_view b, std::size_t at, std::uint32_t size, std::string_view name) {
  if (size != kPcmFmtBytes && size != kPcmFmtExtendedBytes)
    return fail(name, at - 4, expected_found("fmt chunk size 16 (PCM)", kPcmFmtBytes, size));
  if (const auto format = get_u16(b, at); format != kPcmFormat) return fail(name, at, expected_found("PCM format", kPcmFormat, format));
  if (const auto channels = get_u16(b, at + 2); channels != kChannels)
    return fail(name, at + 2, expected_found("channel count", kChannels, channels));
  const std::uint32_t rate = get_u32(b, at + 4);
  if (rate < kMinWavSampleRateHz || rate > kMaxWavSampleRateHz)
    return fail(name, at + 4,
                "expected a sample rate of " + std::to_string(kMinWavSampleRateHz) + " to " + std::to_string(kMaxWavSampleRateHz) +
                    " Hz, found " + std::to_string(rate));
  if (const auto byte_rate = get_u32(b, at + 8); byte_rate != rate * kBlockAlignBytes)
    return fail(name, at + 8, expected_found("byte rate", rate * kBlockAlignBytes, byte_rate));
  if (const auto align = get_u16(b, at + 12); align != kBlockAlignBytes)
    return fail(name, at + 12, expected_found("block align", kBlockAlignBytes, align));
  if (const auto bits = get_u16(b, at + 14); bits != kBitsPerSample)
    return fail(name, at + 14, expected_found("bits per sample", kBitsPerSample, bits));
  if (size == kPcmFmtExtendedBytes) {
    if (const auto extra = get_u16(b, at + 16); extra != 0) return fail(name, at + 16, expected_found("extension size", 0, extra));
  }
  return static_cast<int>(rate);
}

}  // namespace

double duration_s(const Audio& audio) {
  if (audio.sample_rate_hz <= 0) return 0;
  return static_cast<double>(audio.samples.size()) / audio.sample_rate_hz;
}

std::string encode_wav(const Audio& audio) {
  assert(audio.sample_rate_hz >= kMinWavSampleRateHz && audio.sample_rate_hz <= kMaxWavSampleRateHz);
  assert(kWavHeaderBytes + audio.samples.size() * kBlockAlignBytes <= kMaxWavBytes);
  const auto data_bytes = static_cast<std::uint32_t>(audio.samples.size() * kBlockAlignBytes);
  const auto rate = static_cast<std::uint32_t>(audio.sample_rate_hz);

  std::string out;
  out.reserve(kWavHeaderBytes + data_bytes);
  out += "RIFF";
  put_u32(out, static_cast<std::uint32_t>(kWavHeaderBytes - 8) + data_bytes);
  out += "WAVEfmt ";
  put_u32(out, kPcmFmtBytes);
  put_u16(out, kPcmFormat);
  put_u16(out, kChannels);
  put_u32(out, rate);
  put_u32(out, rate * kBlockAlignBytes);
  put_u16(out, kBlockAlignBytes);
  put_u16(out, kBitsPerSample);
  out += "data";
  put_u32(out, data_bytes);
  for (std::int16_t s : audio.samples) put_u16(out, static_cast<std::uint16_t>(s));
  return out;
}

std::expected<Audio, std::string> decode_wav(std::string_view b, std::string_view name) {
  if (b.size() > kMaxWavBytes)
    return fail(name, 0, "expected at most " + std::to_string(kMaxWavBytes) + " bytes, found " + std::to_string(b.size()));
  if (b.size() < kRiffHeaderBytes) return fail(name, b.size(), "file ends inside the 12-byte RIFF header");
  if (b.substr(0, 4) != "RIFF") return fail(name, 0, "expected \"RIFF\", found " + quoted_id(b, 0));
  if (b.substr(8, 4) != "WAVE") return fail(name, 8, "expected \"WAVE\", found " + quoted_id(b, 8));

  std::optional<int> rate;
  std::size_t at = kRiffHeaderBytes;
  while (true) {
    if (b.size() - at < kChunkHeaderBytes)
      return fail(name, at, rate ? "file ends before the data chunk" : "file ends before the fmt chunk");
    const std::uint32_t size = get_u32(b, at + 4);
    const std::size_t body = at + kChunkHeaderBytes;
    const std::size_t available = b.size() - body;
    if (size > available)
      return fail(name, body,
                  quoted_id(b, at) + " chunk needs " + std::to_string(size) + " bytes, file ends after " + std::to_string(available));
    const std::string_view id = b.substr(at, 4);
    if (id == "fmt ") {
      if (rate) return fail(name, at, "expected one fmt chunk, found a second");
      auto parsed = parse_fmt(b, body, size, name);
      if (!parsed) return std::unexpected(std::move(parsed.error()));
      rate = *parsed;
    } else if (id == "data") {
      if (!rate) return fail(name, at, "expected the fmt chunk before the data chunk");
      if (size % kBlockAlignBytes != 0)
        return fail(name, at + 4, "expected an even data size (16-bit samples), found " + std::to_string(size));
      // The RIFF size must account for exactly what the file holds: a mismatch means truncation
      // happened at a chunk boundary or junk was appended.
      const std::uint32_t riff_size = get_u32(b, 4);
      if (riff_size + std::size_t{8} != b.size())
        return fail(name, 4, expected_found("RIFF size (file size - 8)", static_cast<long long>(b.size() - 8), riff_size));
      Audio audio;
      audio.sample_rate_hz = *rate;
      audio.samples.resize(size / kBlockAlignBytes);
      for (std::size_t i = 0; i < audio.samples.size(); ++i) audio.samples[i] = static_cast<std::int16_t>(get_u16(b, body + 2 * i));
      return audio;
    }
    // Chunks are padded to an even length.
    const std::size_t next = body + size + (size & 1);
    if (next > b.size()) return fail(name, body + size, "file ends inside the padding of " + quoted_id(b, at));
    at = next;
  }
}

std::expected<void, std::string> write_wav(const std::string& path, const Audio& audio) {
  if (audio.sample_rate_hz < kMinWavSampleRateHz || audio.sample_rate_hz > kMaxWavSampleRateHz)
    return std::unexpected("wav: " + path + ": cannot write a sample rate of " + std::to_string(audio.sample_rate_hz) + " Hz");
  if (kWavHeaderBytes + audio.samples.size() * kBlockAlignBytes > kMaxWavBytes)
    return std::unexpected("wav: " + path + ": " + std::to_string(audio.samples.size()) + " samples exceed the " +
                           std::to_string(kMaxWavBytes) + "-byte limit");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return std::unexpected("wav: " + path + ": cannot open for writing: " + std::strerror(errno));
  const std::string bytes = encode_wav(audio);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return std::unexpected("wav: " + path + ": write failed: " + std::strerror(errno));
  return {};
}

std::expected<Audio, std::string> read_wav(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected("wav: " + path + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff file_bytes = in.tellg();
  in.seekg(0, std::ios::beg);
  if (file_bytes < 0) return std::unexpected("wav: " + path + ": cannot determine the file size");
  // Read at most one byte past the limit so decode_wav can report an oversized file.
  std::string bytes(std::min(static_cast<std::size_t>(file_bytes), kMaxWavBytes + 1), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.bad()) return std::unexpected("wav: " + path + ": read failed: " + std::strerror(errno));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return decode_wav(bytes, path);
}

}  // namespace fayin::speech
