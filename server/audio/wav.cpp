// The RIFF/WAVE reader and writer of audio/wav.hpp. The layout is Microsoft's "Multimedia Programming Interface
// and Data Specifications 1.0" (1991) and its WAVE_FORMAT_EXTENSIBLE addendum.
#include "audio/wav.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>

namespace fayin::audio {
namespace {

constexpr std::uint16_t kFormatFloat = 3;
constexpr std::size_t kRiffHeaderBytes = 12;         // "RIFF", size, "WAVE"
constexpr std::size_t kChunkHeaderBytes = 8;         // id, size
constexpr std::size_t kFmtBytes = 16;                // the fields of PCMWAVEFORMAT
constexpr std::size_t kFmtWithSizeBytes = 18;        // the same and an empty cbSize, as some writers add
constexpr std::size_t kFmtExtensibleBytes = 40;      // WAVEFORMATEXTENSIBLE
constexpr std::uint16_t kExtensibleExtraBytes = 22;  // its cbSize
// What encode_wav writes.
constexpr std::uint16_t kChannels = 1;
constexpr std::uint16_t kBitsPerSample = 16;
constexpr std::uint16_t kBlockAlignBytes = kChannels * kBitsPerSample / 8;

// KSDATAFORMAT_SUBTYPE_PCM, 00000001-0000-0010-8000-00aa00389b71, as its 16 bytes are stored.
constexpr std::array<unsigned char, 16> kSubtypePcm = {0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x10, 0x00,
                                                       0x80, 0x00, 0x00, 0xAA, 0x00, 0x38, 0x9B, 0x71};

using std::to_string;

std::uint32_t u32(std::string_view b, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + i])); };
  return byte(0) | byte(1) << 8 | byte(2) << 16 | byte(3) << 24;
}

std::uint16_t u16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | static_cast<unsigned char>(b[at + 1]) << 8);
}

void put_u16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>(v >> 8));
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<char>((v >> shift) & 0xff));
}

std::unexpected<std::string> wrong(std::string what) { return std::unexpected(std::move(what)); }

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

std::expected<WavFormat, std::string> parse_fmt(std::string_view fmt) {
  if (fmt.size() < kFmtBytes) return wrong("fmt chunk of " + to_string(fmt.size()) + " bytes, at least 16 are required");
  WavFormat f{u16(fmt, 0), u16(fmt, 2), static_cast<int>(std::min<std::uint32_t>(u32(fmt, 4), 0x7fffffff)), u16(fmt, 14), u16(fmt, 12)};
  const std::uint32_t byte_rate = u32(fmt, 8);
  if (f.tag == kWavFormatExtensible) {
    if (fmt.size() != kFmtExtensibleBytes) return wrong("extensible fmt chunk of " + to_string(fmt.size()) + " bytes, 40 are required");
    if (const std::uint16_t extra = u16(fmt, 16); extra != kExtensibleExtraBytes)
      return wrong("extensible fmt extension of " + to_string(extra) + " bytes, 22 are required");
    if (fmt.substr(24, 16) != std::string_view(reinterpret_cast<const char*>(kSubtypePcm.data()), kSubtypePcm.size()))
      return wrong("extensible format with a subformat other than PCM; only PCM is supported");
    const int valid_bits = u16(fmt, 18);
    if (valid_bits < 1 || valid_bits > f.bits_per_sample)
      return wrong(to_string(valid_bits) + " valid bits in " + to_string(f.bits_per_sample) + "-bit samples");
  } else if (f.tag == kFormatFloat) {
    return wrong("format 3 (IEEE float); only PCM (1, or extensible PCM) is supported");
  } else if (f.tag != kWavFormatPcm) {
    return wrong("format " + to_string(f.tag) + "; only PCM (1, or extensible PCM) is supported");
  } else if (fmt.size() != kFmtBytes && fmt.size() != kFmtWithSizeBytes) {
    return wrong("PCM fmt chunk of " + to_string(fmt.size()) + " bytes, 16 or 18 are required");
  } else if (fmt.size() == kFmtWithSizeBytes && u16(fmt, 16) != 0) {
    return wrong("PCM fmt extension of " + to_string(u16(fmt, 16)) + " bytes, 0 are required");
  }
  if (f.channels < 1 || f.channels > kMaxWavChannels)
    return wrong(to_string(f.channels) + " channels; 1-" + to_string(kMaxWavChannels) + " are supported");
  if (f.sample_rate_hz < kMinWavSampleRateHz || f.sample_rate_hz > kMaxWavSampleRateHz)
    return wrong(to_string(u32(fmt, 4)) + " Hz; " + to_string(kMinWavSampleRateHz) + "-" + to_string(kMaxWavSampleRateHz) +
                 " is supported");
  const int bits = f.bits_per_sample;
  if (bits != 8 && bits != 16 && bits != 24 && bits != 32)
    return wrong(to_string(bits) + " bits per sample; 8, 16, 24 or 32 are supported");
  if (f.block_align_bytes != f.channels * bits / 8)
    return wrong("block align " + to_string(f.block_align_bytes) + " does not match " + to_string(f.channels) + " channels of " +
                 to_string(bits) + " bits");
  if (byte_rate != static_cast<std::uint32_t>(f.sample_rate_hz) * static_cast<std::uint32_t>(f.block_align_bytes))
    return wrong("byte rate " + to_string(byte_rate) + " does not match " + to_string(f.sample_rate_hz) + " Hz of " +
                 to_string(f.block_align_bytes) + "-byte frames");
  return f;
}

}  // namespace

double duration_s(const Audio& audio) {
  if (audio.sample_rate_hz <= 0) return 0;
  return static_cast<double>(audio.samples.size()) / audio.sample_rate_hz;
}

std::expected<Wav, std::string> parse_wav(std::string_view bytes, std::size_t max_bytes) {
  if (bytes.size() > max_bytes) return wrong(to_string(bytes.size()) + " bytes, at most " + to_string(max_bytes) + " are allowed");
  if (bytes.size() < kRiffHeaderBytes || bytes.substr(0, 4) != "RIFF" || bytes.substr(8, 4) != "WAVE") return wrong("not a RIFF/WAVE file");
  if (std::uint64_t{u32(bytes, 4)} + 8 != bytes.size())
    return wrong("RIFF size " + to_string(u32(bytes, 4)) + " does not match the file's " + to_string(bytes.size()) + " bytes");

  std::optional<WavFormat> format;
  std::optional<std::string_view> data;
  std::size_t at = kRiffHeaderBytes;
  while (at < bytes.size()) {
    if (bytes.size() - at < kChunkHeaderBytes) return wrong("truncated chunk header at byte " + to_string(at));
    const std::string_view id = bytes.substr(at, 4);
    const std::uint64_t size = u32(bytes, at + 4);
    const std::size_t body = at + kChunkHeaderBytes;
    if (size > bytes.size() - body)
      return wrong("chunk " + chunk_name(id) + " at byte " + to_string(at) + " claims " + to_string(size) +
                   " bytes, past the end of the file");
    const std::string_view content = bytes.substr(body, static_cast<std::size_t>(size));
    if (id == "fmt ") {
      if (format) return wrong("two fmt chunks");
      auto f = parse_fmt(content);
      if (!f) return std::unexpected(std::move(f.error()));
      format = *f;
    } else if (id == "data") {
      if (data) return wrong("two data chunks");
      if (!format) return wrong("data chunk before the fmt chunk");
      if (size == 0) return wrong("no samples");
      if (size % static_cast<std::uint64_t>(format->block_align_bytes) != 0)
        return wrong("data of " + to_string(size) + " bytes is not a whole number of " + to_string(format->block_align_bytes) +
                     "-byte frames");
      data = content;
    }
    std::uint64_t next = body + size;
    if (size % 2 == 1) {
      if (next == bytes.size()) break;  // the last chunk without its pad byte
      next += 1;
    }
    at = static_cast<std::size_t>(next);
  }
  if (!format) return wrong("no fmt chunk");
  if (!data) return wrong("no data chunk");
  return Wav{*format, *data};
}

std::expected<Audio, std::string> decode_wav(std::string_view bytes, std::size_t max_bytes) {
  auto wav = parse_wav(bytes, max_bytes);
  if (!wav) return std::unexpected(std::move(wav.error()));
  if (wav->format.channels != kChannels || wav->format.bits_per_sample != kBitsPerSample)
    return wrong(to_string(wav->format.channels) + " channels of " + to_string(wav->format.bits_per_sample) +
                 " bits; fayin reads 16-bit mono only");
  Audio audio;
  audio.sample_rate_hz = wav->format.sample_rate_hz;
  audio.samples.resize(wav->data.size() / kBlockAlignBytes);
  for (std::size_t i = 0; i < audio.samples.size(); ++i) audio.samples[i] = static_cast<std::int16_t>(u16(wav->data, 2 * i));
  return audio;
}

std::string encode_wav(const Audio& audio) {
  assert(audio.sample_rate_hz >= kMinWavSampleRateHz && audio.sample_rate_hz <= kMaxWavSampleRateHz);
  assert(!audio.samples.empty());
  assert(kWavHeaderBytes + audio.samples.size() * kBlockAlignBytes <= kMaxWavBytes);
  const auto data_bytes = static_cast<std::uint32_t>(audio.samples.size() * kBlockAlignBytes);
  const auto rate = static_cast<std::uint32_t>(audio.sample_rate_hz);

  std::string out;
  out.reserve(kWavHeaderBytes + data_bytes);
  out += "RIFF";
  put_u32(out, static_cast<std::uint32_t>(kWavHeaderBytes - 8) + data_bytes);
  out += "WAVEfmt ";
  put_u32(out, static_cast<std::uint32_t>(kFmtBytes));
  put_u16(out, kWavFormatPcm);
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

std::expected<void, std::string> write_wav(const std::string& path, const Audio& audio) {
  if (audio.sample_rate_hz < kMinWavSampleRateHz || audio.sample_rate_hz > kMaxWavSampleRateHz)
    return wrong("wav: " + path + ": cannot write a sample rate of " + to_string(audio.sample_rate_hz) + " Hz");
  if (audio.samples.empty()) return wrong("wav: " + path + ": cannot write audio without samples");
  if (kWavHeaderBytes + audio.samples.size() * kBlockAlignBytes > kMaxWavBytes)
    return wrong("wav: " + path + ": " + to_string(audio.samples.size()) + " samples exceed the " + to_string(kMaxWavBytes) +
                 "-byte limit");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return wrong("wav: " + path + ": cannot open for writing: " + std::strerror(errno));
  const std::string bytes = encode_wav(audio);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return wrong("wav: " + path + ": write failed: " + std::strerror(errno));
  return {};
}

std::expected<Audio, std::string> read_wav(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return wrong("wav: " + path + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff file_bytes = in.tellg();
  in.seekg(0, std::ios::beg);
  if (file_bytes < 0) return wrong("wav: " + path + ": cannot determine the file size");
  // Read at most one byte past the limit so that decode_wav reports an oversized file.
  std::string bytes(std::min(static_cast<std::size_t>(file_bytes), kMaxWavBytes + 1), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.bad()) return wrong("wav: " + path + ": read failed: " + std::strerror(errno));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  auto audio = decode_wav(bytes);
  if (!audio) return wrong("wav: " + path + ": " + audio.error());
  return audio;
}

}  // namespace fayin::audio
