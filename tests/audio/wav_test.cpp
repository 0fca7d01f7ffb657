// The WAV reader and writer: what encode_wav writes decodes back exactly at every rate the reader admits; the
// reader refuses damaged and foreign files with a message that says what is wrong (the upload rules, with their
// messages, are pinned through records::check_wav in tests/records/wav_test.cpp); the writer writes only what the
// reader reads.
#include "audio/wav.hpp"
#include "support/read_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fayin::audio {
namespace {

using ::testing::HasSubstr;

Audio test_tone() {
  Audio a;
  a.sample_rate_hz = 22050;
  // extremes, zero and a ramp, so every byte pattern of a sample appears
  a.samples = {0, 1, -1, 32767, -32768, 256, -256};
  for (int i = 0; i < 1000; ++i) a.samples.push_back(static_cast<std::int16_t>(i * 65 - 32000));
  return a;
}

std::string temp_path(const std::string& name) { return (std::filesystem::path(::testing::TempDir()) / ("fayin_wav_" + name)).string(); }

void spit(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes; }

std::uint32_t u32_at(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(b[at + i])} << (8 * i);
  return v;
}

std::uint16_t u16_at(const std::string& b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | static_cast<unsigned char>(b[at + 1]) << 8);
}

void put_u32_at(std::string& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

void put_u16_at(std::string& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<char>(v & 0xff);
  b[at + 1] = static_cast<char>(v >> 8);
}

// The RIFF size set to match the bytes, after a test has inserted or removed some.
void fix_riff_size(std::string& b) { put_u32_at(b, 4, static_cast<std::uint32_t>(b.size() - 8)); }

// encode_wav's file with the fmt chunk saying channels and bits instead (byte rate and block align to match), so
// that only what a test changes is wrong.
std::string with_format(const Audio& audio, std::uint16_t channels, std::uint16_t bits) {
  std::string b = encode_wav(audio);
  const auto block = static_cast<std::uint16_t>(channels * bits / 8);
  put_u16_at(b, 22, channels);
  put_u32_at(b, 28, static_cast<std::uint32_t>(audio.sample_rate_hz) * block);
  put_u16_at(b, 32, block);
  put_u16_at(b, 34, bits);
  return b;
}

// The message decode_wav refuses bytes with.
std::string refusal(std::string_view bytes) {
  auto r = decode_wav(bytes);
  EXPECT_FALSE(r) << "accepted";
  return r ? std::string() : r.error();
}

TEST(Wav, WriteThenReadRoundTripsByteExact) {
  const Audio audio = test_tone();
  const std::string path = temp_path("roundtrip.wav");
  ASSERT_TRUE(write_wav(path, audio));
  const std::string bytes = ::fayin::testing::read_file(path);
  EXPECT_EQ(bytes, encode_wav(audio));

  const auto back = read_wav(path);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->sample_rate_hz, audio.sample_rate_hz);
  EXPECT_EQ(back->samples, audio.samples);
  EXPECT_EQ(encode_wav(*back), bytes);
}

TEST(Wav, WritesTheCanonical44ByteHeader) {
  const Audio audio = test_tone();
  const std::string b = encode_wav(audio);
  const std::size_t data_bytes = 2 * audio.samples.size();
  ASSERT_EQ(b.size(), kWavHeaderBytes + data_bytes);
  EXPECT_EQ(b.substr(0, 4), "RIFF");
  EXPECT_EQ(u32_at(b, 4), 36 + data_bytes);
  EXPECT_EQ(b.substr(8, 8), "WAVEfmt ");
  EXPECT_EQ(u32_at(b, 16), 16U);
  EXPECT_EQ(u16_at(b, 20), 1U);  // PCM
  EXPECT_EQ(u16_at(b, 22), 1U);  // mono
  EXPECT_EQ(u32_at(b, 24), 22050U);
  EXPECT_EQ(u32_at(b, 28), 44100U);
  EXPECT_EQ(u16_at(b, 32), 2U);
  EXPECT_EQ(u16_at(b, 34), 16U);
  EXPECT_EQ(b.substr(36, 4), "data");
  EXPECT_EQ(u32_at(b, 40), data_bytes);
  // little-endian samples: 32767 then -32768 at samples 3 and 4
  EXPECT_EQ(u16_at(b, 44 + 6), 0x7fffU);
  EXPECT_EQ(u16_at(b, 44 + 8), 0x8000U);
}

TEST(Wav, DurationIsSamplesOverRate) {
  Audio a;
  a.sample_rate_hz = 22050;
  a.samples.resize(11025);
  EXPECT_DOUBLE_EQ(duration_s(a), 0.5);
  EXPECT_DOUBLE_EQ(duration_s(Audio{}), 0.0);
}

TEST(Wav, DecodesWhatItEncodesAtEveryRateTheReaderAdmits) {
  for (int rate : {kMinWavSampleRateHz, 16'000, 22'050, 44'100, kMaxWavSampleRateHz}) {
    Audio a = test_tone();
    a.sample_rate_hz = rate;
    const auto back = decode_wav(encode_wav(a));
    ASSERT_TRUE(back) << rate << " Hz: " << back.error();
    EXPECT_EQ(back->sample_rate_hz, rate);
    EXPECT_EQ(back->samples, a.samples) << rate << " Hz";
  }
}

TEST(Wav, ParseGivesTheFormatAndAViewOfTheSamples) {
  Audio a = test_tone();
  a.samples.push_back(0);  // 1008 samples: 504 stereo frames
  const std::string b = with_format(a, 2, 16);
  const auto wav = parse_wav(b);
  ASSERT_TRUE(wav) << wav.error();
  EXPECT_EQ(wav->format.tag, kWavFormatPcm);
  EXPECT_EQ(wav->format.channels, 2);
  EXPECT_EQ(wav->format.sample_rate_hz, 22050);
  EXPECT_EQ(wav->format.bits_per_sample, 16);
  EXPECT_EQ(wav->format.block_align_bytes, 4);
  EXPECT_EQ(wav->data.data(), b.data() + kWavHeaderBytes);
  EXPECT_EQ(wav->data.size(), 2 * a.samples.size());
}

TEST(WavReader, RefusesMoreBytesThanItsLimit) {
  const std::string b = encode_wav(test_tone());
  EXPECT_TRUE(parse_wav(b, b.size()));
  const auto r = parse_wav(b, b.size() - 1);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "2058 bytes, at most 2057 are allowed");
}

TEST(WavReader, RejectsAFileTruncatedInsideTheHeader) {
  const std::string path = temp_path("truncated_header.wav");
  spit(path, encode_wav(test_tone()).substr(0, 30));
  const auto r = read_wav(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: " + path + ": RIFF size 2050 does not match the file's 30 bytes");
}

TEST(WavReader, RejectsAFileTruncatedInsideTheData) {
  std::string b = encode_wav(test_tone()).substr(0, 144);
  EXPECT_EQ(refusal(b), "RIFF size 2050 does not match the file's 144 bytes");
  fix_riff_size(b);  // cut with the RIFF size made to fit: the data chunk claims more than is there
  const auto r = decode_wav(b);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "chunk 'data' at byte 36 claims 2014 bytes, past the end of the file");
}

TEST(WavReader, RejectsAFileShorterThanTheRiffHeader) {
  const auto r = decode_wav("RIFF");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "not a RIFF/WAVE file");
}

TEST(WavReader, RejectsANonPcmFormat) {
  std::string b = encode_wav(test_tone());
  b[20] = 3;  // IEEE float
  const std::string path = temp_path("float.wav");
  spit(path, b);
  const auto r = read_wav(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: " + path + ": format 3 (IEEE float); only PCM (1, or extensible PCM) is supported");
}

TEST(WavReader, DecodesMono16BitOnly) {
  Audio a = test_tone();
  a.samples.push_back(0);  // a whole number of stereo frames
  ASSERT_TRUE(parse_wav(with_format(a, 2, 16)));
  EXPECT_EQ(refusal(with_format(a, 2, 16)), "2 channels of 16 bits; fayin reads 16-bit mono only");
  ASSERT_TRUE(parse_wav(with_format(a, 1, 8)));
  EXPECT_EQ(refusal(with_format(a, 1, 8)), "1 channels of 8 bits; fayin reads 16-bit mono only");
}

TEST(WavReader, RejectsAChannelCountItsBlockAlignDoesNotMatch) {
  std::string b = encode_wav(test_tone());
  b[22] = 2;
  const auto r = decode_wav(b);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "block align 2 does not match 2 channels of 16 bits");
}

TEST(WavReader, RejectsAWrongMagic) {
  std::string b = encode_wav(test_tone());
  b[3] = 'X';
  const auto r = decode_wav(b);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "not a RIFF/WAVE file");
}

TEST(WavReader, RejectsTrailingBytesThatTheRiffSizeDoesNotCover) {
  const std::string b = encode_wav(test_tone()) + "junk";
  const auto r = decode_wav(b);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "RIFF size 2050 does not match the file's 2062 bytes");
}

TEST(WavReader, AcceptsAPcmFmtChunkWithAnEmptyExtensionOnly) {
  const Audio audio = test_tone();
  std::string b = encode_wav(audio);
  b.insert(36, std::string(2, '\0'));  // cbSize 0 after the 16 bytes of PCMWAVEFORMAT
  put_u32_at(b, 16, 18);
  fix_riff_size(b);
  const auto r = decode_wav(b);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->samples, audio.samples);
  put_u16_at(b, 36, 2);
  EXPECT_EQ(refusal(b), "PCM fmt extension of 2 bytes, 0 are required");
  b.insert(38, std::string(2, '\0'));  // a 20-byte fmt chunk
  put_u32_at(b, 16, 20);
  fix_riff_size(b);
  EXPECT_EQ(refusal(b), "PCM fmt chunk of 20 bytes, 16 or 18 are required");
}

TEST(WavReader, SkipsAnUnknownChunkBeforeTheData) {
  const Audio audio = test_tone();
  std::string b = encode_wav(audio);
  // a 5-byte LIST chunk, padded to 6, between fmt and data
  const std::string list = std::string("LIST\x05\0\0\0", 8) + "abcde" + std::string(1, '\0');
  b.insert(36, list);
  fix_riff_size(b);
  const auto r = decode_wav(b);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->samples, audio.samples);
}

TEST(WavReader, NamesAMissingFile) {
  const std::string path = temp_path("does_not_exist.wav");
  const auto r = read_wav(path);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error(), HasSubstr("wav: " + path + ": cannot open"));
}

TEST(WavWriter, ReportsAnUnwritablePath) {
  const auto r = write_wav("/nonexistent-fayin-dir/clip.wav", test_tone());
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error(), HasSubstr("wav: /nonexistent-fayin-dir/clip.wav: cannot open for writing"));
}

TEST(WavWriter, RejectsWhatTheReaderWouldRefuse) {
  for (int rate : {0, kMinWavSampleRateHz - 1, kMaxWavSampleRateHz + 1}) {
    Audio a = test_tone();
    a.sample_rate_hz = rate;
    const auto r = write_wav(temp_path("rate.wav"), a);
    ASSERT_FALSE(r) << rate;
    EXPECT_THAT(r.error(), HasSubstr("cannot write a sample rate of " + std::to_string(rate) + " Hz"));
  }
  Audio silent;
  silent.sample_rate_hz = 22050;
  const auto r = write_wav(temp_path("empty.wav"), silent);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error(), HasSubstr("cannot write audio without samples"));
  std::string header = encode_wav(test_tone()).substr(0, kWavHeaderBytes);  // what an empty Audio would give
  put_u32_at(header, 40, 0);
  fix_riff_size(header);
  EXPECT_EQ(refusal(header), "no samples");
}

}  // namespace
}  // namespace fayin::audio
