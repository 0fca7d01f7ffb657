// check_wav: whether bytes are a RIFF/WAVE file of linear PCM the clinic can play back. A strict walk over the
// RIFF chunks (Microsoft's "Multimedia Programming Interface and Data Specifications 1.0", 1991, and the
// WAVE_FORMAT_EXTENSIBLE addendum): every size is checked against the bytes that remain before it is used,
// in 64-bit arithmetic, so a size near 2^32 cannot wrap.
//
// Decisions where readers differ:
//  - The RIFF size must be exactly the file's size minus 8: a file with trailing bytes, or cut short, is refused.
//  - A chunk of odd size is followed by one pad byte; only the last chunk of the file may lack it (common
//    writers omit it there).
//  - fmt must come before data (players that stream need it first), each exactly once; other chunks (LIST,
//    fact, cue ...) are skipped wherever they are.
//  - data must hold at least one whole frame, and a whole number of frames.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "records/records.hpp"

namespace fayin::records {
namespace {

constexpr std::uint16_t kFormatPcm = 1;
constexpr std::uint16_t kFormatFloat = 3;
constexpr std::uint16_t kFormatExtensible = 0xFFFE;
constexpr std::size_t kRiffHeaderBytes = 12;  // "RIFF", size, "WAVE"
constexpr std::size_t kChunkHeaderBytes = 8;  // id, size
constexpr std::size_t kFmtBytes = 16;         // the fields of PCMWAVEFORMAT
constexpr std::size_t kFmtExtensibleBytes = 40;
constexpr int kMinRate_Hz = 8000;
constexpr int kMaxRate_Hz = 48000;
constexpr int kMaxChannels = 2;

// KSDATAFORMAT_SUBTYPE_PCM, 00000001-0000-0010-8000-00aa00389b71, as its 16 bytes are stored.
constexpr std::array<unsigned char, 16> kSubtypePcm = {0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x10, 0x00,
                                                       0x80, 0x00, 0x00, 0xAA, 0x00, 0x38, 0x9B, 0x71};

std::uint32_t u32(std::string_view b, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + i])); };
  return byte(0) | byte(1) << 8 | byte(2) << 16 | byte(3) << 24;
}

std::uint16_t u16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | static_cast<unsigned char>(b[at + 1]) << 8);
}

RecordsError wrong(std::string what) { return RecordsError{RecordsError::Kind::bad_input, "audio: " + std::move(what)}; }

// A chunk id as it may be printed: four printable ASCII characters, else hex.
std::string chunk_name(std::string_view id) {
  std::string out = "'";
  for (unsigned char c : id) {
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
      continue;
    }
    static constexpr char kHex[] = "0123456789abcdef";
    out += "\\x";
    out.push_back(kHex[c >> 4]);
    out.push_back(kHex[c & 15]);
  }
  return out + "'";
}

struct Format {
  int channels = 0;
  int rate_Hz = 0;
  int bits = 0;
  int block_align = 0;
};

Result<Format> check_fmt(std::string_view fmt) {
  if (fmt.size() < kFmtBytes)
    return std::unexpected(wrong("fmt chunk of " + std::to_string(fmt.size()) + " bytes, at least 16 are required"));
  const std::uint16_t tag = u16(fmt, 0);
  Format f{u16(fmt, 2), static_cast<int>(std::min<std::uint32_t>(u32(fmt, 4), 0x7fffffff)), u16(fmt, 14), u16(fmt, 12)};
  const std::uint32_t byte_rate = u32(fmt, 8);
  if (tag == kFormatExtensible) {
    if (fmt.size() < kFmtExtensibleBytes || u16(fmt, 16) < kFmtExtensibleBytes - 18)
      return std::unexpected(wrong("extensible fmt chunk of " + std::to_string(fmt.size()) + " bytes, 40 are required"));
    if (fmt.substr(24, 16) != std::string_view(reinterpret_cast<const char*>(kSubtypePcm.data()), kSubtypePcm.size()))
      return std::unexpected(wrong("extensible format with a subformat other than PCM; only PCM is supported"));
    const int valid_bits = u16(fmt, 18);
    if (valid_bits < 1 || valid_bits > f.bits)
      return std::unexpected(wrong(std::to_string(valid_bits) + " valid bits in " + std::to_string(f.bits) + "-bit samples"));
  } else if (tag == kFormatFloat) {
    return std::unexpected(wrong("format 3 (IEEE float); only PCM (1, or extensible PCM) is supported"));
  } else if (tag != kFormatPcm) {
    return std::unexpected(wrong("format " + std::to_string(tag) + "; only PCM (1, or extensible PCM) is supported"));
  }
  if (f.channels < 1 || f.channels > kMaxChannels)
    return std::unexpected(wrong(std::to_string(f.channels) + " channels; 1-2 are supported"));
  if (f.rate_Hz < kMinRate_Hz || f.rate_Hz > kMaxRate_Hz)
    return std::unexpected(wrong(std::to_string(u32(fmt, 4)) + " Hz; 8000-48000 is supported"));
  if (f.bits != 8 && f.bits != 16 && f.bits != 24 && f.bits != 32)
    return std::unexpected(wrong(std::to_string(f.bits) + " bits per sample; 8, 16, 24 or 32 are supported"));
  if (f.block_align != f.channels * f.bits / 8)
    return std::unexpected(wrong("block align " + std::to_string(f.block_align) + " does not match " + std::to_string(f.channels) +
                                 " channels of " + std::to_string(f.bits) + " bits"));
  if (byte_rate != static_cast<std::uint32_t>(f.rate_Hz) * static_cast<std::uint32_t>(f.block_align))
    return std::unexpected(wrong("byte rate " + std::to_string(byte_rate) + " does not match " + std::to_string(f.rate_Hz) + " Hz of " +
                                 std::to_string(f.block_align) + "-byte frames"));
  return f;
}

}  // namespace

Result<void> check_wav(std::string_view bytes) {
  if (bytes.size() > kMaxAudioBytes)
    return std::unexpected(wrong(std::to_string(bytes.size()) + " bytes, at most " + std::to_string(kMaxAudioBytes) + " are allowed"));
  if (bytes.size() < kRiffHeaderBytes || bytes.substr(0, 4) != "RIFF" || bytes.substr(8, 4) != "WAVE")
    return std::unexpected(wrong("not a RIFF/WAVE file"));
  const std::uint64_t riff_end = std::uint64_t{u32(bytes, 4)} + 8;
  if (riff_end != bytes.size())
    return std::unexpected(
        wrong("RIFF size " + std::to_string(u32(bytes, 4)) + " does not match the file's " + std::to_string(bytes.size()) + " bytes"));

  std::optional<Format> format;
  bool has_data = false;
  std::size_t at = kRiffHeaderBytes;
  while (at < bytes.size()) {
    if (bytes.size() - at < kChunkHeaderBytes) return std::unexpected(wrong("truncated chunk header at byte " + std::to_string(at)));
    const std::string_view id = bytes.substr(at, 4);
    const std::uint64_t size = u32(bytes, at + 4);
    const std::uint64_t body = at + kChunkHeaderBytes;
    if (size > bytes.size() - body)
      return std::unexpected(wrong("chunk " + chunk_name(id) + " at byte " + std::to_string(at) + " claims " + std::to_string(size) +
                                   " bytes, past the end of the file"));
    const std::string_view content = bytes.substr(body, size);
    if (id == "fmt ") {
      if (format) return std::unexpected(wrong("two fmt chunks"));
      auto f = check_fmt(content);
      if (!f) return std::unexpected(f.error());
      format = *f;
    } else if (id == "data") {
      if (has_data) return std::unexpected(wrong("two data chunks"));
      if (!format) return std::unexpected(wrong("data chunk before the fmt chunk"));
      if (size == 0) return std::unexpected(wrong("no samples"));
      if (size % static_cast<std::uint64_t>(format->block_align) != 0)
        return std::unexpected(wrong("data of " + std::to_string(size) + " bytes is not a whole number of " +
                                     std::to_string(format->block_align) + "-byte frames"));
      has_data = true;
    }
    std::uint64_t next = body + size;
    if (size % 2 == 1) {
      if (next == bytes.size()) break;  // the last chunk without its pad byte
      next += 1;
    }
    at = static_cast<std::size_t>(next);
  }
  if (!format) return std::unexpected(wrong("no fmt chunk"));
  if (!has_data) return std::unexpected(wrong("no data chunk"));
  return {};
}

}  // namespace fayin::records
