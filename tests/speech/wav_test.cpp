#include "speech/wav.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fayin::speech {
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

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes; }

std::uint32_t u32_at(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(b[at + i])} << (8 * i);
  return v;
}

std::uint16_t u16_at(const std::string& b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | static_cast<unsigned char>(b[at + 1]) << 8);
}

TEST(Wav, WriteThenReadRoundTripsByteExact) {
  const Audio audio = test_tone();
  const std::string path = temp_path("roundtrip.wav");
  ASSERT_TRUE(write_wav(path, audio));
  const std::string bytes = slurp(path);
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

TEST(WavReader, RejectsAFileTruncatedInsideTheHeader) {
  const std::string path = temp_path("truncated_header.wav");
  spit(path, encode_wav(test_tone()).substr(0, 30));
  const auto r = read_wav(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: " + path + ": byte 20: \"fmt \" chunk needs 16 bytes, file ends after 10");
}

TEST(WavReader, RejectsAFileTruncatedInsideTheData) {
  const std::string path = temp_path("truncated_data.wav");
  spit(path, encode_wav(test_tone()).substr(0, 144));
  const auto r = read_wav(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: " + path + ": byte 44: \"data\" chunk needs 2014 bytes, file ends after 100");
}

TEST(WavReader, RejectsAFileShorterThanTheRiffHeader) {
  const auto r = decode_wav("RIFF", "tiny.wav");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: tiny.wav: byte 4: file ends inside the 12-byte RIFF header");
}

TEST(WavReader, RejectsANonPcmFormat) {
  std::string b = encode_wav(test_tone());
  b[20] = 3;  // IEEE float
  const std::string path = temp_path("float.wav");
  spit(path, b);
  const auto r = read_wav(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: " + path + ": byte 20: expected PCM format 1, found 3");
}

TEST(WavReader, RejectsStereo) {
  std::string b = encode_wav(test_tone());
  b[22] = 2;
  const auto r = decode_wav(b, "stereo.wav");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: stereo.wav: byte 22: expected channel count 1, found 2");
}

TEST(WavReader, RejectsEightBitSamples) {
  std::string b = encode_wav(test_tone());
  b[34] = 8;
  const auto r = decode_wav(b, "8bit.wav");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: 8bit.wav: byte 34: expected bits per sample 16, found 8");
}

TEST(WavReader, RejectsAWrongMagic) {
  std::string b = encode_wav(test_tone());
  b[3] = 'X';
  const auto r = decode_wav(b, "rifx.wav");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "wav: rifx.wav: byte 0: expected \"RIFF\", found \"RIFX\"");
}

TEST(WavReader, RejectsTrailingBytesThatTheRiffSizeDoesNotCover) {
  const std::string b = encode_wav(test_tone()) + "junk";
  const auto r = decode_wav(b, "junk.wav");
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error(), HasSubstr("junk.wav: byte 4: expected RIFF size (file size - 8)"));
}

TEST(WavReader, SkipsAnUnknownChunkBeforeTheData) {
  const Audio audio = test_tone();
  std::string b = encode_wav(audio);
  // a 5-byte LIST chunk, padded to 6, between fmt and data
  const std::string list = std::string("LIST\x05\0\0\0", 8) + "abcde" + std::string(1, '\0');
  b.insert(36, list);
  const std::uint32_t riff = u32_at(b, 4) + static_cast<std::uint32_t>(list.size());
  for (std::size_t i = 0; i < 4; ++i) b[4 + i] = static_cast<char>((riff >> (8 * i)) & 0xff);
  const auto r = decode_wav(b, "list.wav");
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

TEST(WavWriter, RejectsASampleRateTheReaderWouldRefuse) {
  Audio a = test_tone();
  a.sample_rate_hz = 0;
  const auto r = write_wav(temp_path("rate0.wav"), a);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error(), HasSubstr("cannot write a sample rate of 0 Hz"));
}

}  // namespace
}  // namespace fayin::speech
