// Stored tone-numbered texts as people read them: marks where pinyin puts them, the Hanzi of a library word.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "text/front_end.hpp"
#include "text/library.hpp"
#include "text/tone_marks.hpp"

namespace fayin::text {
namespace {

TEST(ToneMarks, ToneMarksGoWherePinyinPutsThem) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"zhi1", "zhī"}, {"zi1", "zī"},   {"shi4", "shì"},   {"lv4", "lǜ"},   {"nve4", "nüè"},
      {"xiu1", "xiū"}, {"gui4", "guì"}, {"zhou1", "zhōu"}, {"hao3", "hǎo"}, {"xue2", "xué"},
      {"er2", "ér"},   {"ma5", "ma"},   {"ma0", "ma"},     {"lv", "lü"},    {"a1", "ā"},
  };
  for (const auto& [numbered, marked] : cases) EXPECT_EQ(tone_marked_pinyin(numbered), marked) << numbered;
}

TEST(ToneMarks, MarksEverySyllableOfAText) {
  EXPECT_EQ(tone_marked_text("zhi1 dao4"), "zhī dào");
  EXPECT_EQ(tone_marked_text("zi1"), "zī");
  EXPECT_EQ(tone_marked_text(""), "");
}

TEST(ToneMarks, ReadableTextPutsTheHanziOfEveryLibraryWordFirst) {
  ASSERT_FALSE(common_words().empty());
  for (const CommonWord& w : common_words()) {
    // The library writes its words with marks; the store keeps them numbered, and the marks come back.
    const auto syllables = parse_text(w.text);
    ASSERT_TRUE(syllables) << w.text;
    EXPECT_EQ(readable_text(to_tone_numbered(*syllables)), std::string(w.hanzi) + " " + std::string(w.text)) << w.text;
  }
  EXPECT_EQ(readable_text("lao3 shi1"), "老师 lǎo shī");
  EXPECT_EQ(readable_text("zhi1"), "zhī");
}

TEST(ToneMarks, ReadableTextPutsTheTypedHanziFirstElseTheLibrarysWord) {
  EXPECT_EQ(readable_text("zhi1 dao4", "知道"), "知道 zhī dào");
  EXPECT_EQ(readable_text("shi4", "事"), "事 shì") << "the characters typed, whichever of 是 事 市 they were";
  EXPECT_EQ(readable_text("lao3 shi1", "老师"), "老师 lǎo shī") << "once, not twice";
  EXPECT_EQ(readable_text("lao3 shi1", ""), "老师 lǎo shī") << "without typed Hanzi, the library's word";
  EXPECT_EQ(readable_text("zi1", ""), "zī");
}

TEST(ToneMarks, AMixedTextReadsAsItsCharactersThenTheWholeReadingOnce) {
  EXPECT_EQ(typed_hanzi("你好 ma5"), "你好");
  EXPECT_EQ(typed_hanzi("你好ma5"), "你好");
  EXPECT_EQ(typed_hanzi("ma5 你好"), "你好");
  EXPECT_EQ(typed_hanzi("我 ài 你"), "我 你") << "a syllable typed between two characters leaves a space";
  EXPECT_EQ(typed_hanzi("我\u3000xi'an\u3000你"), "我 你");
  EXPECT_EQ(typed_hanzi("知道"), "知道");
  EXPECT_EQ(typed_hanzi("你好，世界"), "你好，世界") << "punctuation typed with the characters stays";
  EXPECT_EQ(typed_hanzi("zhi1 dao4"), "");
  EXPECT_EQ(typed_hanzi(""), "");
  EXPECT_EQ(typed_hanzi("  知道\u3000"), "知道");
  EXPECT_EQ(typed_hanzi("nǚ 儿"), "儿");
  EXPECT_EQ(readable_text("ni3 hao3 ma5", "你好 ma5"), "你好 nǐ hǎo ma") << "not 你好 ma5 nǐ hǎo ma";
  EXPECT_EQ(readable_text("wo3 ai4 ni3", "我 ai4 你"), "我 你 wǒ ài nǐ");
  EXPECT_EQ(readable_text("lao3 shi1", "lao3 shi1"), "老师 lǎo shī") << "typed pinyin alone reads as pinyin";
}

}  // namespace
}  // namespace fayin::text
