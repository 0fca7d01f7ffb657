#include "text/pinyin.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fayin::text {
namespace {

using Phonemes = std::vector<std::string>;

Syllable parse_ok(std::string_view token) {
  auto s = parse_pinyin_syllable(token, 1);
  EXPECT_TRUE(s) << token << ": " << (s ? "" : format_error(s.error()));
  return s ? *s : Syllable{};
}

// Everything but the source, which keeps the token as written.
void expect_same_syllable(std::string_view a, std::string_view b) {
  const Syllable x = parse_ok(a);
  const Syllable y = parse_ok(b);
  EXPECT_EQ(x.pinyin, y.pinyin) << a << " vs " << b;
  EXPECT_EQ(x.initial, y.initial) << a << " vs " << b;
  EXPECT_EQ(x.final_name, y.final_name) << a << " vs " << b;
  EXPECT_EQ(x.tone, y.tone) << a << " vs " << b;
  EXPECT_EQ(x.phonemes, y.phonemes) << a << " vs " << b;
}

TextError parse_error(std::string_view token, std::size_t column) {
  auto s = parse_pinyin_syllable(token, column);
  EXPECT_FALSE(s) << token << " parsed as " << (s ? s->pinyin : "");
  return s ? TextError{} : s.error();
}

TEST(Pinyin, ToneMarksAndToneNumbersGiveIdenticalSyllables) {
  const std::pair<std::string_view, std::string_view> pairs[] = {
      {"zhī", "zhi1"}, {"chí", "chi2"},   {"lǚ", "lv3"},   {"nüè", "nve4"}, {"yuàn", "yuan4"},
      {"ér", "er2"},   {"xiǎo", "xiao3"}, {"guò", "guo4"}, {"mā", "ma1"},   {"ǖ", "v1"},
  };
  for (const auto& [marked, numbered] : pairs) expect_same_syllable(marked, numbered);
  EXPECT_EQ(parse_ok("zhī").tone, 1);
  EXPECT_EQ(parse_ok("chí").tone, 2);
  EXPECT_EQ(parse_ok("lǚ").tone, 3);
  EXPECT_EQ(parse_ok("nüè").tone, 4);
}

TEST(Pinyin, CombiningMarksEqualPrecomposedVowels) {
  expect_same_syllable("zhi\u0304", "zhī");
  expect_same_syllable("ma\u030C", "mǎ");
  expect_same_syllable("lu\u0308\u0300", "lǜ");
  expect_same_syllable("e\u0302", "ê");
  EXPECT_EQ(parse_ok("xue\u0301").pinyin, "xue2");
}

TEST(Pinyin, UColonVAndUmlautSpellTheSameU) {
  for (std::string_view token : {"lu:4", "lv4", "lü4", "lǜ", "LÜ4", "LU:4", "LV4", "lu\u0308\u0300"}) {
    const Syllable s = parse_ok(token);
    EXPECT_EQ(s.pinyin, "lv4") << token;
    EXPECT_EQ(s.final_name, "ü") << token;
    EXPECT_EQ(s.phonemes, (Phonemes{"l", "v"})) << token;
  }
  EXPECT_EQ(parse_ok("nu:3").pinyin, "nv3");
  EXPECT_EQ(parse_ok("nu:e4").final_name, "üe");
}

TEST(Pinyin, UpperCaseIsFolded) {
  for (std::string_view token : {"ZHI1", "Zhī", "ZHĪ", "zHi1"}) EXPECT_EQ(parse_ok(token).pinyin, "zhi1") << token;
  EXPECT_EQ(parse_ok("Ēr").pinyin, "er1");
}

// Documented choice: a syllable with neither tone mark nor number is neutral, tone 5.
TEST(Pinyin, FiveZeroAndNoToneAreNeutral) {
  for (std::string_view token : {"ma5", "ma0", "ma", "MA"}) {
    const Syllable s = parse_ok(token);
    EXPECT_EQ(s.tone, 5) << token;
    EXPECT_EQ(s.pinyin, "ma5") << token;
  }
}

TEST(Pinyin, PinyinIsCanonicalToneNumberedAscii) {
  const std::pair<std::string_view, std::string_view> cases[] = {
      {"yī", "yi1"},    {"wǔ", "wu3"}, {"yuè", "yue4"}, {"jué", "jue2"},   {"lǜ", "lv4"},     {"nǚ", "nv3"},  {"lüè", "lve4"},
      {"lue4", "lve4"}, {"ér", "er2"}, {"ma", "ma5"},   {"xún", "xun2"},   {"wòng", "weng4"}, {"i1", "yi1"},  {"ü3", "yu3"},
      {"ê", "eh5"},     {"ế", "eh2"},  {"yǘ", "yu2"},   {"shéi", "shei2"}, {"Ōu", "ou1"},     {"qu4", "qu4"},
  };
  for (const auto& [token, pinyin] : cases) EXPECT_EQ(parse_ok(token).pinyin, pinyin) << token;
}

TEST(Pinyin, PhonemesAreTheInitialThenTheFinalsSegments) {
  EXPECT_EQ(parse_ok("xiǎo").phonemes, (Phonemes{"x", "i", "A", "u"}));
  EXPECT_EQ(parse_ok("zhuàng").phonemes, (Phonemes{"zh", "u", "A", "ng"}));
  EXPECT_EQ(parse_ok("yún").phonemes, (Phonemes{"v", "n"}));
  EXPECT_EQ(parse_ok("wēng").phonemes, (Phonemes{"u", "e", "ng"}));
  EXPECT_EQ(parse_ok("hóng").phonemes, (Phonemes{"h", "u", "ng"}));
  EXPECT_EQ(parse_ok("xióng").phonemes, (Phonemes{"x", "i", "u", "ng"}));
  EXPECT_EQ(parse_ok("wēn").phonemes, (Phonemes{"u", "@", "n"}));
  EXPECT_EQ(parse_ok("liù").phonemes, (Phonemes{"l", "i", "o", "u"}));
  EXPECT_EQ(parse_ok("guì").phonemes, (Phonemes{"g", "u", "e", "i"}));
  EXPECT_EQ(parse_ok("ér").phonemes, (Phonemes{"er"}));
}

TEST(Pinyin, SourceAndColumnAreKept) {
  const auto s = parse_pinyin_syllable("Zhī", 7);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->source, "Zhī");
  EXPECT_EQ(s->column, 7u);
}

TEST(Pinyin, UnknownSyllableIsAnErrorNamingTokenAndColumn) {
  const TextError e = parse_error("zhx1", 5);
  EXPECT_EQ(e.token, "zhx1");
  EXPECT_EQ(e.column, 5u);
  EXPECT_EQ(format_error(e), "text: \"zhx1\" at column 5: not a Mandarin syllable");
}

TEST(Pinyin, ToneMarkAndToneNumberTogetherIsAnError) {
  const TextError e = parse_error("zhī1", 3);
  EXPECT_EQ(format_error(e), "text: \"zhī1\" at column 3: tone mark and tone number together");
}

TEST(Pinyin, MalformedTonesAreErrors) {
  EXPECT_EQ(parse_error("zhi6", 1).message, "tone number must be 1-5, or 0 for the neutral tone");
  EXPECT_EQ(parse_error("zh1i", 1).message, "a tone number must end the syllable");
  EXPECT_EQ(parse_error("zhīí", 1).message, "two tone marks");
  EXPECT_EQ(parse_error("z\u0304hi", 1).message, "tone mark not on a vowel");
  EXPECT_EQ(parse_error("lo:", 1).message, "':' only follows u (u: is ü)");
  EXPECT_EQ(parse_error("1", 1).message, "not a Mandarin syllable");
  EXPECT_EQ(parse_error("zhi#", 1).message, "not a Mandarin syllable");
}

TEST(Pinyin, InterjectionsAreErrorsThatSaySo) {
  for (std::string_view token : {"m2", "ḿ", "ň", "hm", "ng2", "yō"}) {
    const TextError e = parse_error(token, 1);
    EXPECT_NE(e.message.find("interjection"), std::string::npos) << token << ": " << e.message;
  }
}

}  // namespace
}  // namespace fayin::text
