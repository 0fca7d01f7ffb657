#include "text/pinyin_phrases.hpp"

#include <gtest/gtest.h>

#include "text/hanzi.hpp"

namespace fayin::text {
namespace {

std::vector<PinyinPhrase> parsed_ok(std::string_view text) {
  auto phrases = parse_pinyin_phrases(text);
  EXPECT_TRUE(phrases) << phrases.error();
  return phrases ? *phrases : std::vector<PinyinPhrase>{};
}

// The shape of pinyin 4.0.0's lib/cjs/pinyin.js: code before and after the object, one member a line.
constexpr std::string_view kModule =
    "'use strict';\n"
    "const dict = {};\n"
    "dict[0x957f] = \"cháng,zhǎng\"; /* 长 */\n"
    "const phrases_dict = {\n"
    "    \"便宜\": [[\"pián\"], [\"yí\"]],\n"
    "    \"阿Ｑ\": [[\"ā\"], [\"Ｑ\"]],\n"
    "    \"朝阳\": [[\"zhāo\",\"cháo\"], [\"yáng\"]],\n"
    "    \"长\": [[\"cháng\"]],\n"
    "    \"东西南北客\": [[\"dōng\"], [\"xi\"], [\"nán\"], [\"běi\"], [\"kè\"]]\n"
    "};\n"
    "function _classCallCheck(instance, Constructor) {}\n";

TEST(PinyinPhrases, ReadsEachWordOfTwoOrMoreHanziWithItsReadingAsWritten) {
  const auto phrases = parsed_ok(kModule);
  ASSERT_EQ(phrases.size(), 2u) << "阿Ｑ has a letter, 朝阳 two readings of 朝, 长 one character";
  EXPECT_EQ(phrases[0].hanzi, U"便宜");
  EXPECT_EQ(phrases[0].reading, "pián yí");
  EXPECT_EQ(phrases[1].hanzi, U"东西南北客");
  EXPECT_EQ(phrases[1].reading, "dōng xi nán běi kè") << "a neutral tone is written without a mark";
}

TEST(PinyinPhrases, MalformedObjectIsAnErrorSayingWhere) {
  EXPECT_EQ(parse_pinyin_phrases("const dict = {};\n").error(), "no line \"const phrases_dict = {\"");
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"便宜\": [[\"pián\"], [\"yí\"]],\n").error(),
            "no line \"};\" after \"const phrases_dict = {\"");
  EXPECT_EQ(parse_pinyin_phrases("x\nconst phrases_dict = {\n    \"便宜\" [[\"pián\"]],\n};\n").error(), "line 3: expected ': ['");
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"便宜\": [[\"pián\"] [\"yí\"]],\n};\n").error(),
            "line 2: expected ',' or ']'");
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"便宜\": [[pián]],\n};\n").error(), "line 2: expected a quoted syllable");
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"便宜\": [[\"pián\"]], x\n};\n").error(),
            "line 2: expected the end of the line");
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"便宜\": [],\n};\n").error(), "line 2: expected '['")
      << "a word without syllables";
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"便宜\": [[\"\"], [\"yí\"]],\n};\n").error(),
            "line 2: expected one syllable, not \"\"");
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"便宜\": [[\"pián yí\"]],\n};\n").error(),
            "line 2: expected one syllable, not \"pián yí\"");
  EXPECT_EQ(parse_pinyin_phrases("const phrases_dict = {\n    \"朝阳\": [[\"zhāo\", \"\"], [\"yáng\"]],\n};\n").error(),
            "line 2: expected one syllable, not \"\"");
}

TEST(PinyinPhrases, AWordWithMoreOrFewerSyllablesThanCharactersIsSkipped) {
  const auto phrases = parsed_ok(
      "const phrases_dict = {\n    \"便宜\": [[\"pián\"]],\n    \"东西\": [[\"dōng\"], [\"xi\"], [\"xi\"]],\n"
      "    \"长城\": [[\"cháng\"], [\"chéng\"]],\n};\n");
  ASSERT_EQ(phrases.size(), 1u);
  EXPECT_EQ(phrases[0].hanzi, U"长城");
}

TEST(PinyinPhrases, MissingFileIsAnErrorNamingIt) {
  const auto phrases = read_pinyin_phrases("/nonexistent/pinyin.js");
  ASSERT_FALSE(phrases);
  EXPECT_EQ(phrases.error(), "phrases: /nonexistent/pinyin.js: No such file or directory");
}

TEST(PinyinPhrases, ReadsTheInstalledPackagesPhrases) {
  const auto path = built_in_phrases_path();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs " << path << " (npm ci in data/pinyin; deploy/install.sh does it)";
  const auto phrases = read_pinyin_phrases(path);
  ASSERT_TRUE(phrases) << phrases.error();
  // pinyin 4.0.0 lists 41,140 phrases; 14 have a character that is not a Hanzi, 2 give a syllable two readings.
  EXPECT_EQ(phrases->size(), 41'124u);
}

}  // namespace
}  // namespace fayin::text
