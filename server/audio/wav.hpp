#pragma once
// WAV files: the one reader of RIFF/WAVE bytes (uploaded attempts, fayin's own files) and the writer of fayin's
// mono 16-bit audio. parse_wav checks a file of linear PCM and says where its samples are; decode_wav also reads
// them, for the mono 16-bit audio fayin makes; encode_wav writes the canonical 44-byte header ("RIFF" size
// "WAVE", a 16-byte "fmt " chunk, then "data"). The standard library alone: speech/ (espeak) and records/
// (uploads) both use it.
//
// Messages say what is wrong without saying of what ("96000 Hz; 8000-48000 is supported", "chunk 'data' at
// byte 36 claims 320 bytes, past the end of the file"): a caller puts its own prefix before them ("audio: " for
// an upload, "wav: <path>: " for a file).
#include <cstddef>
#include <cstdint>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::audio {

struct Audio {
  int sample_rate_hz = 0;
  std::vector<std::int16_t> samples;  // mono, one sample per frame
};

// Length of the audio in seconds (0 when the sample rate is not positive).
double duration_s(const Audio& audio);

// What the reader accepts; anything outside is a damaged or foreign file (or one the clinic cannot play back).
inline constexpr int kMinWavSampleRateHz = 8'000;
inline constexpr int kMaxWavSampleRateHz = 48'000;
inline constexpr int kMaxWavChannels = 2;
// Largest file the reader loads by default (about 12 minutes at 44.1 kHz); bounds the memory a file can claim.
// Uploads pass their own, smaller limit (records::kMaxAudioBytes).
inline constexpr std::size_t kMaxWavBytes = std::size_t{64} << 20;
// Size of the canonical header encode_wav writes.
inline constexpr std::size_t kWavHeaderBytes = 44;

inline constexpr std::uint16_t kWavFormatPcm = 1;
inline constexpr std::uint16_t kWavFormatExtensible = 0xFFFE;  // WAVE_FORMAT_EXTENSIBLE; parse_wav admits its PCM subformat only

struct WavFormat {
  std::uint16_t tag = 0;  // kWavFormatPcm or kWavFormatExtensible (of PCM)
  int channels = 0;       // 1 to kMaxWavChannels
  int sample_rate_hz = 0;
  int bits_per_sample = 0;    // 8, 16, 24 or 32
  int block_align_bytes = 0;  // one frame: channels * bits_per_sample / 8
};

struct Wav {
  WavFormat format;
  std::string_view data;  // the samples' bytes: a view into the parsed bytes, a whole number (at least 1) of frames
};

// Checks that bytes are a RIFF/WAVE file of linear PCM (format 1, or WAVE_FORMAT_EXTENSIBLE with the PCM
// subformat) with 1-2 channels, 8-48 kHz and 8/16/24/32 bits, at most max_bytes in all, and returns its format
// and samples. Strict, where readers differ:
//  - the RIFF size must be exactly the file's size minus 8: a file with trailing bytes, or cut short, is refused;
//  - every chunk's size is checked against the bytes that remain before it is used, in 64-bit arithmetic, so a
//    size near 2^32 cannot wrap;
//  - a chunk of odd size is followed by one pad byte; only the last chunk of the file may lack it;
//  - fmt comes before data, each exactly once; other chunks (LIST, fact, cue ...) are skipped wherever they are;
//  - the fmt chunk of PCM is 16 bytes, or 18 with an empty extension; an extensible one 40 with a 22-byte one;
//    its byte rate and block align agree with its channels, rate and bits;
//  - data holds at least one whole frame, and a whole number of frames.
std::expected<Wav, std::string> parse_wav(std::string_view bytes, std::size_t max_bytes = kMaxWavBytes);

// parse_wav, and then the samples of a mono 16-bit file (what fayin writes; others are refused).
std::expected<Audio, std::string> decode_wav(std::string_view bytes, std::size_t max_bytes = kMaxWavBytes);

// The complete file: 44-byte header then the samples, little-endian; decode_wav reads it back exactly.
// Precondition: kMinWavSampleRateHz <= sample_rate_hz <= kMaxWavSampleRateHz, at least one sample, and the
// file fits kMaxWavBytes (write_wav checks all three and reports them; encode_wav asserts).
std::string encode_wav(const Audio& audio);

// Writes encode_wav(audio) to path, replacing the file. Errors name the path: "wav: out.wav: ...".
std::expected<void, std::string> write_wav(const std::string& path, const Audio& audio);

// Reads and decodes the file at path (at most kMaxWavBytes). Errors name the path: "wav: in.wav: ...".
std::expected<Audio, std::string> read_wav(const std::string& path);

}  // namespace fayin::audio
