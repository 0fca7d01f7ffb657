// Readers reproduce artk's text exports byte for byte, read the real files with their verified facts, and
// name the file, offset or line when an input is truncated or corrupt.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <bit>
#include <cstring>
#include <limits>

#include "ema/carstens_pos.hpp"
#include "ema/est_track.hpp"
#include "ema/mview.hpp"
#include "ema_fixture.hpp"

namespace fayin::ema {
namespace {

using testing::read_file;
using testing::shared_ema;

std::vector<std::byte> bytes_of(const std::string& s) {
  std::vector<std::byte> b(s.size());
  std::memcpy(b.data(), s.data(), s.size());
  return b;
}

std::vector<std::byte> file(const std::string& dir, const std::string& name) { return bytes_of(read_file(shared_ema() / dir / name)); }

TEST(PosReader, Ag500ReproducesArtkExportByteExact) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto pos = read_ag500_pos(file("artk-format-fixtures", "ag500.pos"), "ag500.pos");
  ASSERT_TRUE(pos) << pos.error().message;
  EXPECT_EQ(pos->frame_count(), 10u);
  EXPECT_EQ(pos_text_export(*pos), read_file(shared_ema() / "artk-format-fixtures" / "ag500.txt"));
}

TEST(PosReader, Ag501ReproducesArtkExportByteExact) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto pos = read_ag501_pos(file("artk-format-fixtures", "ag501.pos"), "ag501.pos");
  ASSERT_TRUE(pos) << pos.error().message;
  EXPECT_EQ(pos->channels, 16);
  EXPECT_EQ(pos->sample_rate_hz, 250.0);
  EXPECT_EQ(pos->frame_count(), 10u);
  EXPECT_EQ(pos_text_export(*pos), read_file(shared_ema() / "artk-format-fixtures" / "ag501.txt"));
}

TEST(PosReader, Ag501SweepSeeksToHeaderLength) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto pos = read_ag501_pos(file("ag501-greek", "0021.pos"), "0021.pos");
  ASSERT_TRUE(pos) << pos.error().message;
  EXPECT_EQ(pos->channels, 16);
  EXPECT_EQ(pos->sample_rate_hz, 250.0);
  EXPECT_EQ(pos->frame_count(), 5021u);
  // Sockets 9-16 are all zeros; HL-HR are 160.51 +- 0.06 mm apart (PROVENANCE.md).
  for (int ch = 8; ch < 16; ++ch) EXPECT_EQ(pos->value(100, ch, 0), 0.0f);
  const double dx = pos->value(0, 0, 0) - pos->value(0, 1, 0), dy = pos->value(0, 0, 1) - pos->value(0, 1, 1),
               dz = pos->value(0, 0, 2) - pos->value(0, 1, 2);
  EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), 160.51, 0.3);
  auto other = read_ag501_pos(file("ag501-greek", "0022.pos"), "0022.pos");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->frame_count(), 4740u);
}

TEST(PosReader, TruncatedAg500NamesByteOffset) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto bytes = file("artk-format-fixtures", "ag500.pos");
  bytes.resize(bytes.size() - 10);
  auto pos = read_ag500_pos(bytes, "cut.pos");
  ASSERT_FALSE(pos);
  EXPECT_EQ(pos.error().message.find("ema: cut.pos: byte 3024: truncated frame 9"), 0u) << pos.error().message;
}

TEST(PosReader, Ag501RejectsCorruptLengthLine) {
  auto bad = read_ag501_pos(bytes_of("AG50xDATA_V002\n0000zz70\nNumberOfChannels=16\n"), "bad.pos");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad.pos: line 2"), std::string::npos) << bad.error().message;
  auto beyond = read_ag501_pos(bytes_of("AG50xDATA_V002\n00009999\nNumberOfChannels=16\n"), "short.pos");
  ASSERT_FALSE(beyond);
  EXPECT_NE(beyond.error().message.find("header length 9999"), std::string::npos);
}

TEST(EstReader, BinaryReproducesAsciiTwinByteExact) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto bin = read_est_track(file("artk-format-fixtures", "esttrack.bin"), "esttrack.bin");
  ASSERT_TRUE(bin) << bin.error().message;
  const std::string txt = read_file(shared_ema() / "artk-format-fixtures" / "esttrack.txt");
  auto ascii = read_est_track(bytes_of(txt), "esttrack.txt");
  ASSERT_TRUE(ascii) << ascii.error().message;
  EXPECT_EQ(bin->frame_count(), 10u);
  EXPECT_EQ(bin->channel_count(), 84u);
  for (std::size_t f = 0; f < bin->frame_count(); ++f) EXPECT_NEAR(bin->times_s[f], ascii->times_s[f], 1e-7);  // ascii has 6 decimals
  EXPECT_EQ(bin->values, ascii->values);
  EXPECT_EQ(bin->channel_names, ascii->channel_names);
  EXPECT_EQ(est_ascii(*ascii), txt);  // the ascii reader keeps every header feature
  bin->features = ascii->features;    // the binary file has none (file_type, name are artk's)
  EXPECT_EQ(est_ascii(*bin), txt);
}

TEST(EstReader, BigEndianEqualsLittleEndian) {
  FAYIN_REQUIRE_SHARED_EMA();
  std::string s = read_file(shared_ema() / "artk-format-fixtures" / "esttrack.bin");
  const std::size_t order = s.find("ByteOrder 01");
  ASSERT_NE(order, std::string::npos);
  s.replace(order, 12, "ByteOrder 10");
  const std::size_t data = s.find("EST_Header_End\n") + 15;
  for (std::size_t i = data; i + 4 <= s.size(); i += 4) std::swap(s[i], s[i + 3]), std::swap(s[i + 1], s[i + 2]);
  auto big = read_est_track(bytes_of(s), "big.bin");
  auto little = read_est_track(file("artk-format-fixtures", "esttrack.bin"), "esttrack.bin");
  ASSERT_TRUE(big) << big.error().message;
  ASSERT_TRUE(little);
  EXPECT_EQ(big->values, little->values);
  EXPECT_EQ(big->times_s, little->times_s);
}

TEST(EstReader, TruncatedBinaryNamesByte) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto bytes = file("artk-format-fixtures", "esttrack.bin");
  bytes.resize(bytes.size() - 100);
  auto t = read_est_track(bytes, "cut.bin");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("ema: cut.bin: byte "), std::string::npos);
  EXPECT_NE(t.error().message.find("expected 3440 bytes of data"), std::string::npos) << t.error().message;
}

// fuzz/corpus/est/regression-break-flag-2.6e20: a binary frame's break flag past int's range was converted to int
// (undefined) when the track was printed as ascii; it is printed as read.
TEST(EstReader, AsciiExportPrintsAnyBreakFlag) {
  std::string s =
      "EST_File Track\nDataType binary\nByteOrder 01\nNumFrames 3\nNumChannels 1\nBreaksPresent true\n"
      "Channel_0 tt_x\nEST_Header_End\n";
  for (float v : {0.0f, 1.0f, 1.5f, 0.01f, 2.6e20f, 2.0f, 0.02f, std::numeric_limits<float>::quiet_NaN(), 3.0f}) {
    char b[4];
    std::memcpy(b, &v, 4);
    s.append(b, 4);
  }
  auto t = read_est_track(bytes_of(s), "breaks.bin");
  ASSERT_TRUE(t) << t.error().message;
  const std::string ascii = est_ascii(*t);
  EXPECT_NE(ascii.find("\n0.000000\t1 \t1.500000 \n"), std::string::npos) << ascii;
  EXPECT_NE(ascii.find("\n0.010000\t2.6e+20 \t2.000000 \n"), std::string::npos) << ascii;
  EXPECT_NE(ascii.find("\n0.020000\tnan \t3.000000 \n"), std::string::npos) << ascii;
}

TEST(EstReader, AsciiBadValueNamesLine) {
  auto t = read_est_track(bytes_of("EST_File Track\nDataType ascii\nNumFrames 2\nNumChannels 1\nEST_Header_End\n"
                                   "0.0\t1 \t1.0 \n0.01\t1 \tabc \n"),
                          "bad.txt");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().message, "ema: bad.txt: line 7: column 3: expected a number, got \"abc\"");
}

TEST(MochaReader, ReadsTimeBreakAndTwentyChannels) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::vector<std::string> names = {"ui_x", "li_x", "ul_x", "ll_x", "tt_x", "ui_y", "li_y", "ul_y", "ll_y", "tt_y",
                                          "tb_x", "td_x", "v_x",  "****", "bn_x", "tb_y", "td_y", "v_y",  "****", "bn_y"};
  auto t = read_est_columns(read_file(shared_ema() / "mocha-timit-fsew0" / "fsew0_001.ema"), "fsew0_001.ema", names);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->frame_count(), 966u);
  EXPECT_FLOAT_EQ(t->times_s.back(), 1.93f);
  EXPECT_FLOAT_EQ(t->value(0, 0), 6.324606f);
  // ul_x about -9.6 mm, td_x about 47.5 mm on average, in 0.01 mm units (PROVENANCE.md).
  EXPECT_NEAR(t->value(0, 2) / 100.0, -9.6, 1.5);
  EXPECT_NEAR(t->value(0, 11) / 100.0, 47.5, 5.0);
  auto wrong = read_est_columns("0.0 1 2 3\n", "x.ema", names);
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().message, "ema: x.ema: line 1: expected 22 columns (time, break, 20 channels), got 4");
}

TEST(MviewReader, ReadsHaskinsSensorsAndLabels) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto raw = read_mview((shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat").string());
  ASSERT_TRUE(raw) << raw.error().message;
  EXPECT_EQ(raw->sample_rate_hz, 100.0);
  EXPECT_EQ(raw->frame_count(), 262u);
  std::vector<std::string> names;
  for (const RawChannel& c : raw->channels) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"TR", "TB", "TT", "UL", "LL", "ML", "JAW", "JAWL"}));
  ASSERT_EQ(raw->phones.size(), 29u);
  EXPECT_EQ(raw->phones[0].label, "sp");
  EXPECT_EQ(raw->phones[1].label, "DH");
  EXPECT_EQ(raw->phones[2].label, "AH0");
  EXPECT_FALSE(raw->words.empty());
  EXPECT_GT(raw->phones.back().end_s, raw->phones.front().start_s);
}

// tests/ema/data/mview-char-overflow.mat (fuzz/corpus/mview/regression-char-array-overflow.mat, found by
// fuzz/mview_fuzz.cpp): a PHONES label whose char array's dims promise more characters than its data hold. The label
// was copied for the dims, past the end of what matio read (a heap overflow); then cut to what matio read; now the
// walk before libmatio (ema/mat_check.hpp) refuses the file.
TEST(MviewReader, CharArrayShorterThanItsDims) {
  auto raw = read_mview(::fayin::testing::source_dir() + "/tests/ema/data/mview-char-overflow.mat");
  ASSERT_FALSE(raw);
  EXPECT_TRUE(raw.error().message.starts_with("ema: mview-char-overflow.mat: byte ")) << raw.error().message;
  EXPECT_NE(raw.error().message.find("promise"), std::string::npos) << raw.error().message;
}

TEST(MviewReader, RejectsNonMatFile) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto raw = read_mview((shared_ema() / "mocha-timit-fsew0" / "fsew0_001.lab").string());
  ASSERT_FALSE(raw);
  EXPECT_NE(raw.error().message.find("fsew0_001.lab: byte 0: expected a MATLAB"), std::string::npos) << raw.error().message;
}

}  // namespace
}  // namespace fayin::ema
