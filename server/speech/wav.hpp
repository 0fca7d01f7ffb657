#pragma once
// Mono 16-bit PCM audio and its RIFF/WAVE file form. fayin writes the canonical 44-byte header
// ("RIFF" size "WAVE", a 16-byte "fmt " chunk, then "data"); the reader is strict about every field it
// needs and reports the byte offset and what it expected, because it also reads uploaded recordings.
#include <cstddef>
#include <cstdint>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::speech {

struct Audio {
  int sample_rate_hz = 0;
  std::vector<std::int16_t> samples;  // mono, one sample per frame
};

// Length of the audio in seconds (0 when the sample rate is not positive).
double duration_s(const Audio& audio);

// Sample rates the reader accepts; anything outside is a damaged or foreign file.
inline constexpr int kMinWavSampleRateHz = 8'000;
inline constexpr int kMaxWavSampleRateHz = 192'000;
// Largest file the reader loads (about 12 minutes at 44.1 kHz); bounds the memory an upload can claim.
inline constexpr std::size_t kMaxWavBytes = std::size_t{64} << 20;
// Size of the canonical header encode_wav writes.
inline constexpr std::size_t kWavHeaderBytes = 44;

// The complete file: 44-byte header then the samples, little-endian.
// Precondition: kMinWavSampleRateHz <= sample_rate_hz <= kMaxWavSampleRateHz and the file fits
// kMaxWavBytes (write_wav checks both and reports them; encode_wav asserts).
std::string encode_wav(const Audio& audio);

// Parses a WAVE file held in memory. `name` is used in messages only:
// "wav: clip.wav: byte 20: expected PCM format 1, found 3". Chunks other than "fmt " and "data"
// (LIST, fact ...) are skipped; the format must be PCM, mono, 16 bits.
std::expected<Audio, std::string> decode_wav(std::string_view bytes, std::string_view name);

// Writes encode_wav(audio) to path, replacing the file.
std::expected<void, std::string> write_wav(const std::string& path, const Audio& audio);

// Reads and decodes the file at path (errors name the path).
std::expected<Audio, std::string> read_wav(const std::string& path);

}  // namespace fayin::speech
