// A request's text through the front end (text/field_text.hpp): tone-numbered, counted, and kept as typed when a
// syllable of it was read from a Hanzi, without the white space around it; pinyin (marks or numbers) keeps none.
#include <gtest/gtest.h>

#include "text/field_text.hpp"
#include "unihan_fixture.hpp"

namespace fayin::text {
namespace {

using FieldTextWithUnihan = WithUnihan;

TEST_F(FieldTextWithUnihan, HanziAreKeptAsTypedAndPinyinIsNot) {
  const auto hanzi = tone_numbered_field("target", " 知道\u3000", 200);
  ASSERT_TRUE(hanzi) << hanzi.error();
  EXPECT_EQ(hanzi->tone_numbered, "zhi1 dao4");
  EXPECT_EQ(hanzi->syllables, 2u);
  EXPECT_EQ(hanzi->hanzi, "知道") << "the ASCII and the ideographic space around it go";
  const auto mixed = tone_numbered_field("target", "你好 ma5", 200);
  ASSERT_TRUE(mixed) << mixed.error();
  EXPECT_EQ(mixed->tone_numbered, "ni3 hao3 ma5");
  EXPECT_EQ(mixed->hanzi, "你好 ma5") << "kept whole: the text as typed";
  for (const char* pinyin : {"zhī dào", "zhi1 dao4", "  zhi1  "}) {
    const auto read = tone_numbered_field("target", pinyin, 200);
    ASSERT_TRUE(read) << read.error();
    EXPECT_EQ(read->hanzi, "") << pinyin;
  }
  const auto refused = tone_numbered_field("target", "知x", 200);
  ASSERT_FALSE(refused);
  EXPECT_TRUE(refused.error().starts_with("target: ")) << refused.error();
}

}  // namespace
}  // namespace fayin::text
