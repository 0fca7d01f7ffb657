// check_wav: RIFF/WAVE files of linear PCM pass; every other format, every size that does not fit and every
// chunk out of place is refused with a message that says what is wrong. Files are built byte by byte here.
#include <gtest/gtest.h>

#include "records/records.hpp"
#include "records_fixture.hpp"

namespace fayin::records {
namespace {

// The message check_wav refuses bytes with (and that it refuses them as bad_input).
std::string refusal(std::string_view bytes) {
  auto checked = check_wav(bytes);
  EXPECT_FALSE(checked.has_value()) << "accepted";
  if (checked) return "";
  EXPECT_EQ(checked.error().kind, RecordsError::Kind::bad_input);
  EXPECT_TRUE(checked.error().message.starts_with("audio: ")) << checked.error().message;
  return checked.error().message;
}

TEST(CheckWav, AcceptsSixteenKilohertzSixteenBitMono) {
  const std::string wav = make_wav();
  EXPECT_EQ(wav.size(), 44u + 320u);
  EXPECT_TRUE(check_wav(wav).has_value()) << check_wav(wav).error().message;
}

TEST(CheckWav, AcceptsEveryRateChannelCountAndDepthInRange) {
  for (std::uint32_t rate : {8000u, 11025u, 22050u, 44100u, 48000u})
    for (std::uint16_t channels : {std::uint16_t{1}, std::uint16_t{2}})
      for (int b : {8, 16, 24, 32}) {
        const auto bits = static_cast<std::uint16_t>(b);
        const std::string wav = make_wav(WavSpec{1, channels, rate, bits, 100});
        auto ok = check_wav(wav);
        EXPECT_TRUE(ok.has_value()) << rate << " Hz " << channels << " ch " << bits << " bits: " << ok.error().message;
      }
}

TEST(CheckWav, AcceptsExtensiblePcmAndRefusesExtensibleFloat) {
  WavSpec s{0xFFFE, 2, 48000, 24, 50};
  EXPECT_TRUE(check_wav(make_wav(s)).has_value()) << check_wav(make_wav(s)).error().message;
  s.extensible_pcm = false;
  EXPECT_EQ(refusal(make_wav(s)), "audio: extensible format with a subformat other than PCM; only PCM is supported");
  // An extensible fmt cut to the 16 bytes of plain PCM lacks its subformat.
  const std::string short_ext = riff(chunk("fmt ", fmt_body(WavSpec{0xFFFE}).substr(0, 16)) + chunk("data", samples({})));
  EXPECT_EQ(refusal(short_ext), "audio: extensible fmt chunk of 16 bytes, 40 are required");
}

TEST(CheckWav, RefusesFmtChunksOfAnotherSizeThanTheirFormatHas) {
  // PCM: the 16 bytes of PCMWAVEFORMAT, or 18 with an empty cbSize.
  const std::string pcm = fmt_body({});
  EXPECT_TRUE(check_wav(riff(chunk("fmt ", pcm + std::string(2, '\0')) + chunk("data", samples({})))).has_value());
  EXPECT_EQ(refusal(riff(chunk("fmt ", pcm + std::string("\x02\0xx", 4)) + chunk("data", samples({})))),
            "audio: PCM fmt chunk of 20 bytes, 16 or 18 are required");
  EXPECT_EQ(refusal(riff(chunk("fmt ", pcm + std::string("\x02\0", 2)) + chunk("data", samples({})))),
            "audio: PCM fmt extension of 2 bytes, 0 are required");
  // Extensible: 40 bytes, of which cbSize says 22.
  const std::string ext = fmt_body(WavSpec{0xFFFE});
  EXPECT_EQ(refusal(riff(chunk("fmt ", ext + "xx") + chunk("data", samples({})))),
            "audio: extensible fmt chunk of 42 bytes, 40 are required");
  std::string short_extra = ext;
  short_extra[16] = 20;
  EXPECT_EQ(refusal(riff(chunk("fmt ", short_extra) + chunk("data", samples({})))),
            "audio: extensible fmt extension of 20 bytes, 22 are required");
}

TEST(CheckWav, SkipsOtherChunksAndPadsOddOnes) {
  // A LIST chunk of odd size (padded) before fmt, another after data: both skipped.
  const std::string list = chunk("LIST", "INFOabc");
  EXPECT_EQ(list.size(), 8u + 7u + 1u);
  const std::string wav = riff(list + chunk("fmt ", fmt_body({})) + chunk("data", samples({})) + chunk("id3 ", "x"));
  EXPECT_TRUE(check_wav(wav).has_value()) << check_wav(wav).error().message;
  // 8-bit mono with an odd number of frames: data is odd, padded when not last...
  const WavSpec odd{1, 1, 8000, 8, 101};
  EXPECT_TRUE(check_wav(riff(chunk("fmt ", fmt_body(odd)) + chunk("data", samples(odd)) + chunk("LIST", "INFO"))).has_value());
  // ...and as the last chunk it may lack its pad byte.
  EXPECT_TRUE(check_wav(riff(chunk("fmt ", fmt_body(odd)) + chunk("data", samples(odd), false))).has_value());
  // Not so in the middle: without the pad the next chunk's header is read one byte early.
  const std::string unpadded = riff(chunk("fmt ", fmt_body(odd)) + chunk("LIST", "abc", false) + chunk("data", samples(odd)));
  EXPECT_FALSE(check_wav(unpadded).has_value());
}

TEST(CheckWav, RefusesWhatIsNotRiffWave) {
  const std::string wav = make_wav();
  EXPECT_EQ(refusal(""), "audio: not a RIFF/WAVE file");
  EXPECT_EQ(refusal(wav.substr(0, 11)), "audio: not a RIFF/WAVE file");
  EXPECT_EQ(refusal("RIFX" + wav.substr(4)), "audio: not a RIFF/WAVE file");
  EXPECT_EQ(refusal(wav.substr(0, 8) + "AVI " + wav.substr(12)), "audio: not a RIFF/WAVE file");
  EXPECT_EQ(refusal("ID3\x03" + wav.substr(4)), "audio: not a RIFF/WAVE file");
}

TEST(CheckWav, RefusesATruncatedFile) {
  const std::string wav = make_wav();
  EXPECT_EQ(refusal(wav.substr(0, wav.size() - 1)), "audio: RIFF size 356 does not match the file's 363 bytes");
  EXPECT_EQ(refusal(wav + "x"), "audio: RIFF size 356 does not match the file's 365 bytes") << "trailing bytes";
  // Cut inside the data with the RIFF size fixed up: the data chunk claims more than is there.
  std::string cut = riff(wav.substr(12, wav.size() - 12 - 100));
  EXPECT_EQ(refusal(cut), "audio: chunk 'data' at byte 36 claims 320 bytes, past the end of the file");
  // Cut inside a chunk header.
  EXPECT_EQ(refusal(riff(chunk("fmt ", fmt_body({})) + "dat")), "audio: truncated chunk header at byte 36");
}

TEST(CheckWav, RefusesChunkSizesThatOverflow) {
  // A size near 2^32: offset + size would wrap in 32 bits; it must not pass as a small number.
  std::string body = chunk("fmt ", fmt_body({}));
  body += "data";
  put32(body, 0xFFFFFFF8u);
  body += samples({});
  EXPECT_EQ(refusal(riff(body)), "audio: chunk 'data' at byte 36 claims 4294967288 bytes, past the end of the file");
  std::string huge_fmt = "fmt ";
  put32(huge_fmt, 0xFFFFFFFFu);
  huge_fmt += fmt_body({});
  EXPECT_EQ(refusal(riff(huge_fmt + chunk("data", samples({})))),
            "audio: chunk 'fmt ' at byte 12 claims 4294967295 bytes, past the end of the file");
  // A RIFF size of 2^32 - 1 for a small file.
  std::string wav = make_wav();
  wav[4] = wav[5] = wav[6] = wav[7] = '\xff';
  EXPECT_EQ(refusal(wav), "audio: RIFF size 4294967295 does not match the file's 364 bytes");
}

TEST(CheckWav, RefusesRatesChannelsAndDepthsOutOfRange) {
  EXPECT_EQ(refusal(make_wav(WavSpec{1, 1, 96000, 16})), "audio: 96000 Hz; 8000-48000 is supported");
  EXPECT_EQ(refusal(make_wav(WavSpec{1, 1, 7999, 16})), "audio: 7999 Hz; 8000-48000 is supported");
  EXPECT_EQ(refusal(make_wav(WavSpec{1, 3, 16000, 16})), "audio: 3 channels; 1-2 are supported");
  EXPECT_EQ(refusal(make_wav(WavSpec{1, 0, 16000, 16, 0})), "audio: 0 channels; 1-2 are supported");
  EXPECT_EQ(refusal(make_wav(WavSpec{1, 1, 16000, 12})), "audio: 12 bits per sample; 8, 16, 24 or 32 are supported");
}

TEST(CheckWav, RefusesFormatsOtherThanPcm) {
  EXPECT_EQ(refusal(make_wav(WavSpec{3, 1, 16000, 32})), "audio: format 3 (IEEE float); only PCM (1, or extensible PCM) is supported");
  EXPECT_EQ(refusal(make_wav(WavSpec{6, 1, 8000, 8})), "audio: format 6; only PCM (1, or extensible PCM) is supported") << "A-law";
  EXPECT_EQ(refusal(make_wav(WavSpec{0x55, 1, 16000, 16})), "audio: format 85; only PCM (1, or extensible PCM) is supported") << "MP3";
}

TEST(CheckWav, RefusesOversizeFiles) {
  // 1,000,000 bytes in all pass; one more does not.
  const std::uint32_t frames = (1'000'000 - 44) / 2;
  const std::string max = make_wav(WavSpec{1, 1, 16000, 16, frames});
  ASSERT_EQ(max.size(), 1'000'000u);
  EXPECT_TRUE(check_wav(max).has_value());
  const std::string over = riff(chunk("fmt ", fmt_body({})) + chunk("data", samples(WavSpec{1, 1, 16000, 16, frames})) + "x");
  EXPECT_EQ(refusal(std::string(1'000'001, 'R')), "audio: 1000001 bytes, at most 1000000 are allowed");
  EXPECT_EQ(refusal(over), "audio: 1000001 bytes, at most 1000000 are allowed");
}

TEST(CheckWav, RefusesMissingDuplicateAndMisorderedChunks) {
  const std::string fmt = chunk("fmt ", fmt_body({}));
  const std::string data = chunk("data", samples({}));
  EXPECT_EQ(refusal(riff(data)), "audio: data chunk before the fmt chunk");
  EXPECT_EQ(refusal(riff(data + fmt)), "audio: data chunk before the fmt chunk");
  EXPECT_EQ(refusal(riff(fmt)), "audio: no data chunk");
  EXPECT_EQ(refusal(riff("")), "audio: no fmt chunk");
  EXPECT_EQ(refusal(riff(chunk("LIST", "INFO"))), "audio: no fmt chunk");
  EXPECT_EQ(refusal(riff(fmt + fmt + data)), "audio: two fmt chunks");
  EXPECT_EQ(refusal(riff(fmt + data + data)), "audio: two data chunks");
}

TEST(CheckWav, RefusesInconsistentFmtAndPartialFrames) {
  EXPECT_EQ(refusal(riff(chunk("fmt ", fmt_body({}).substr(0, 14)) + chunk("data", samples({})))),
            "audio: fmt chunk of 14 bytes, at least 16 are required");
  std::string fmt = fmt_body({});
  fmt[12] = 4;  // block align 4 for 1 channel of 16 bits
  EXPECT_EQ(refusal(riff(chunk("fmt ", fmt) + chunk("data", samples({})))), "audio: block align 4 does not match 1 channels of 16 bits");
  fmt = fmt_body({});
  fmt[8] = 1;  // byte rate 32000 -> 32001
  EXPECT_EQ(refusal(riff(chunk("fmt ", fmt) + chunk("data", samples({})))),
            "audio: byte rate 32001 does not match 16000 Hz of 2-byte frames");
  EXPECT_EQ(refusal(riff(chunk("fmt ", fmt_body({})) + chunk("data", samples({}).substr(1)))),
            "audio: data of 319 bytes is not a whole number of 2-byte frames");
  EXPECT_EQ(refusal(riff(chunk("fmt ", fmt_body({})) + chunk("data", ""))), "audio: no samples");
  std::string ext = fmt_body(WavSpec{0xFFFE});
  ext[18] = 17;  // 17 valid bits in 16-bit samples
  EXPECT_EQ(refusal(riff(chunk("fmt ", ext) + chunk("data", samples({})))), "audio: 17 valid bits in 16-bit samples");
}

TEST(CheckWav, NamesUnprintableChunkIds) {
  std::string body = chunk("fmt ", fmt_body({}));
  body += std::string("\x01\xff", 2) + "ab";
  put32(body, 1000);
  EXPECT_EQ(refusal(riff(body)), "audio: chunk '\\x01\\xffab' at byte 36 claims 1000 bytes, past the end of the file");
}

}  // namespace
}  // namespace fayin::records
