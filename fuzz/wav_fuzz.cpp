// WAV files (audio/wav.hpp), as an upload (records::check_wav at the upload limit) and a file fayin reads
// (decode_wav) take them: parse_wav at the upload limit and at the file limit, then decode_wav.
//
// Checked: what parses has a format in the reader's ranges and samples that lie inside the input and are a whole
// number of frames, at least one; what decodes is what parsed, and survives encode_wav + decode_wav unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "audio/wav.hpp"

namespace {

namespace au = fayin::audio;

// records::kMaxAudioBytes, the upload limit (not linked here: records brings the store and auth).
constexpr std::size_t kUploadLimitBytes = 1'000'000;

[[noreturn]] void fail(const char* what, std::size_t size) {
  std::fprintf(stderr, "wav_fuzz: %s (input of %zu bytes)\n", what, size);
  std::abort();
}

void check(const au::Wav& wav, std::string_view bytes) {
  const au::WavFormat& f = wav.format;
  if (f.tag != au::kWavFormatPcm && f.tag != au::kWavFormatExtensible) fail("a format tag other than PCM", bytes.size());
  if (f.channels < 1 || f.channels > au::kMaxWavChannels) fail("a channel count out of range", bytes.size());
  if (f.sample_rate_hz < au::kMinWavSampleRateHz || f.sample_rate_hz > au::kMaxWavSampleRateHz) fail("a rate out of range", bytes.size());
  if (f.bits_per_sample % 8 != 0 || f.bits_per_sample < 8 || f.bits_per_sample > 32) fail("a sample depth out of range", bytes.size());
  if (f.block_align_bytes != f.channels * f.bits_per_sample / 8) fail("a block align that does not fit the format", bytes.size());
  if (wav.data.data() < bytes.data() || wav.data.data() + wav.data.size() > bytes.data() + bytes.size())
    fail("samples outside the input", bytes.size());
  if (wav.data.empty() || wav.data.size() % static_cast<std::size_t>(f.block_align_bytes) != 0)
    fail("samples that are not a whole number of frames", bytes.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto upload = au::parse_wav(bytes, kUploadLimitBytes);
  const auto file = au::parse_wav(bytes);
  if (upload) check(*upload, bytes);
  if (file) check(*file, bytes);
  if (upload.has_value() != file.has_value() && size <= kUploadLimitBytes) fail("the limit changed a verdict within it", size);

  const auto audio = au::decode_wav(bytes);
  if (audio.has_value() && !file) fail("decoded what does not parse", size);
  if (!audio) return 0;
  if (audio->sample_rate_hz != file->format.sample_rate_hz || audio->samples.size() * 2 != file->data.size())
    fail("decoded other samples than parsed", size);
  const auto again = au::decode_wav(au::encode_wav(*audio));
  if (!again || again->sample_rate_hz != audio->sample_rate_hz || again->samples != audio->samples)
    fail("encode_wav + decode_wav changed the audio", size);
  return 0;
}
