#include "text/front_end.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "unihan_fixture.hpp"

namespace fayin::text {
namespace {

using Phonemes = std::vector<std::string>;

std::vector<Syllable> parse_ok(std::string_view text, const HanziDictionary* hanzi = nullptr) {
  auto s = parse_text(text, hanzi);
  EXPECT_TRUE(s) << text << ": " << (s ? "" : format_error(s.error()));
  return s ? *s : std::vector<Syllable>{};
}

std::string pinyin_of(std::string_view text, const HanziDictionary* hanzi = nullptr) { return to_tone_numbered(parse_ok(text, hanzi)); }

TextError parse_error(std::string_view text, const HanziDictionary* hanzi = nullptr) {
  auto s = parse_text(text, hanzi);
  EXPECT_FALSE(s) << text << " parsed as " << (s ? to_tone_numbered(*s) : "");
  return s ? TextError{} : s.error();
}

struct TextPhonemes {
  std::string_view text;
  Phonemes phonemes;
};

void expect_phonemes(std::span<const TextPhonemes> table) {
  for (const TextPhonemes& row : table) {
    const auto syllables = parse_ok(row.text);
    ASSERT_EQ(syllables.size(), 1u) << row.text;
    EXPECT_EQ(syllables[0].phonemes, row.phonemes) << row.text;
  }
}

// The paper's Table 1: texts of the RMS evaluation.
TEST(FrontEnd, PaperTable1TextsGiveTheirPhonemes) {
  const std::vector<TextPhonemes> table = {
      {"gē", {"g", "e"}},  {"nē", {"n", "e"}},     {"lē", {"l", "e"}},     {"rī", {"r", "iii"}},   {"dē", {"d", "e"}},
      {"qī", {"q", "i"}},  {"zī", {"z", "ii"}},    {"zhī", {"zh", "iii"}}, {"hē", {"h", "e"}},     {"xī", {"x", "i"}},
      {"cī", {"c", "ii"}}, {"chī", {"ch", "iii"}}, {"sī", {"s", "ii"}},    {"shī", {"sh", "iii"}},
  };
  expect_phonemes(table);
}

// The paper's Table 3: the perception test's texts.
TEST(FrontEnd, PaperTable3TextsGiveTheirPhonemes) {
  const std::vector<TextPhonemes> table = {
      {"a", {"a"}},         {"o", {"o"}},           {"e", {"e"}},           {"i", {"i"}},           {"u", {"u"}},
      {"gē", {"g", "e"}},   {"dē", {"d", "e"}},     {"lē", {"l", "e"}},     {"nē", {"n", "e"}},     {"qī", {"q", "i"}},
      {"xī", {"x", "i"}},   {"hē", {"h", "e"}},     {"zī", {"z", "ii"}},    {"cī", {"c", "ii"}},    {"sī", {"s", "ii"}},
      {"rī", {"r", "iii"}}, {"zhī", {"zh", "iii"}}, {"chī", {"ch", "iii"}}, {"shī", {"sh", "iii"}},
  };
  expect_phonemes(table);
}

// The paper's Table 2: pairs a hearing-impaired child confuses; each differs in exactly one phoneme.
TEST(FrontEnd, PaperTable2PairsDifferInOnePhoneme) {
  const std::vector<std::pair<std::string_view, std::pair<Phonemes, Phonemes>>> pairs = {
      {"u/ü", {{"u"}, {"v"}}},
      {"a/o", {{"a"}, {"o"}}},
      {"e/i", {{"e"}, {"i"}}},
      {"gē/dē", {{"g", "e"}, {"d", "e"}}},
      {"lē/nē", {{"l", "e"}, {"n", "e"}}},
      {"xī/qī", {{"x", "i"}, {"q", "i"}}},
      {"rī/chī", {{"r", "iii"}, {"ch", "iii"}}},
      {"zī/zhī", {{"z", "ii"}, {"zh", "iii"}}},
      {"cī/chī", {{"c", "ii"}, {"ch", "iii"}}},
      {"sī/shī", {{"s", "ii"}, {"sh", "iii"}}},
  };
  for (const auto& [text, expected] : pairs) {
    const auto syllables = parse_ok(text);
    ASSERT_EQ(syllables.size(), 2u) << text;
    EXPECT_EQ(syllables[0].phonemes, expected.first) << text;
    EXPECT_EQ(syllables[1].phonemes, expected.second) << text;
    EXPECT_NE(syllables[0].phonemes, syllables[1].phonemes) << text;
  }
  // zi/zhi, ci/chi, si/shi differ in both segments: the apical vowel follows the initial's place.
  const auto zi_zhi = parse_ok("zī zhī");
  EXPECT_EQ(zi_zhi[0].final_name, "-i[ɿ]");
  EXPECT_EQ(zi_zhi[1].final_name, "-i[ʅ]");
}

TEST(FrontEnd, ZhiIsZhPlusTheRetroflexVowel) {
  const auto syllables = parse_ok("zhī");
  ASSERT_EQ(syllables.size(), 1u);
  const Syllable& s = syllables[0];
  EXPECT_EQ(s.source, "zhī");
  EXPECT_EQ(s.column, 1u);
  EXPECT_EQ(s.pinyin, "zhi1");
  EXPECT_EQ(s.initial, "zh");
  EXPECT_EQ(s.final_name, "-i[ʅ]");
  EXPECT_EQ(s.tone, 1);
  EXPECT_EQ(s.phonemes, (Phonemes{"zh", "iii"}));
}

TEST(FrontEnd, ToneMarksAndNumbersGiveTheSamePinyin) {
  EXPECT_EQ(pinyin_of("zhī chī shī rì"), "zhi1 chi1 shi1 ri4");
  EXPECT_EQ(pinyin_of("zhi1 chi1 shi1 ri4"), "zhi1 chi1 shi1 ri4");
  EXPECT_EQ(pinyin_of("nǚ lǜ nu:3 lv4 NÜ3"), "nv3 lv4 nv3 lv4 nv3");
}

TEST(FrontEnd, ToneNumbersSeparateSyllables) {
  const auto syllables = parse_ok("ni3hao3ma5");
  ASSERT_EQ(syllables.size(), 3u);
  EXPECT_EQ(to_tone_numbered(syllables), "ni3 hao3 ma5");
  EXPECT_EQ(syllables[1].source, "hao3");
  EXPECT_EQ(syllables[1].column, 4u);
  EXPECT_EQ(syllables[2].column, 8u);
}

TEST(FrontEnd, ApostrophesAndHyphensSeparateSyllables) {
  EXPECT_EQ(pinyin_of("Xī'ān"), "xi1 an1");
  EXPECT_EQ(pinyin_of("xi'an"), "xi5 an5");
  EXPECT_EQ(pinyin_of("xī-ān"), "xi1 an1");
  EXPECT_EQ(pinyin_of("xī’ān"), "xi1 an1");
}

TEST(FrontEnd, PunctuationSeparatesTokens) {
  EXPECT_EQ(pinyin_of("zhī，chī。shī！sī？rì、zì,cí.sì!a?o;e:i"), "zhi1 chi1 shi1 si1 ri4 zi4 ci2 si4 a5 o5 e5 yi5");
  EXPECT_EQ(pinyin_of("  zhi1\tchi1\n（shi1）"), "zhi1 chi1 shi1");
}

TEST(FrontEnd, EmptyOrPunctuationOnlyTextHasNoSyllables) {
  EXPECT_TRUE(parse_ok("").empty());
  EXPECT_TRUE(parse_ok(" ，。 ").empty());
}

// Documented choice: toneless pinyin is the neutral tone; concatenated toneless syllables are not split.
TEST(FrontEnd, ToneLessPinyinIsNeutralAndNotSegmented) {
  EXPECT_EQ(pinyin_of("ma"), "ma5");
  EXPECT_EQ(format_error(parse_error("nihao")), "text: \"nihao\" at column 1: not a Mandarin syllable");
}

TEST(FrontEnd, UnknownSyllableErrorNamesTokenAndColumn) {
  EXPECT_EQ(format_error(parse_error("zhī zhx1")), "text: \"zhx1\" at column 5: not a Mandarin syllable");
}

TEST(FrontEnd, ToneMarkWithToneNumberIsAnError) {
  EXPECT_EQ(format_error(parse_error("ni3 hǎo3")), "text: \"hǎo3\" at column 5: tone mark and tone number together");
}

TEST(FrontEnd, InvalidUtf8ErrorNamesTheByteColumn) {
  // z h ī(2 bytes) space: the stray byte is the sixth.
  EXPECT_EQ(format_error(parse_error("zhī \xff")), "text: \"\\xff\" at column 6: invalid UTF-8 (the column counts bytes)");
  EXPECT_EQ(parse_error("a\xe7\x9f").column, 2u) << "truncated sequence";
  EXPECT_EQ(parse_error("\xc0\xaf").column, 1u) << "overlong form";
}

TEST(FrontEnd, CharacterThatIsNeitherPinyinNorHanziIsAnError) {
  EXPECT_EQ(format_error(parse_error("zhi1 あ")), "text: \"あ\" at column 6: not pinyin or a Chinese character");
  EXPECT_EQ(parse_error("a#").token, "#");
}

TEST(FrontEnd, HanziWithoutADictionaryIsAnErrorNamingTheCharacter) {
  const TextError e = parse_error("zhi1 吃饭", nullptr);
  EXPECT_EQ(e.token, "吃");
  EXPECT_EQ(e.column, 6u);
  EXPECT_NE(e.message.find("Unihan"), std::string::npos) << e.message;
}

TEST(FrontEnd, InterjectionIsAnErrorThatSaysSo) {
  EXPECT_EQ(format_error(parse_error("hm")), "text: \"hm\" at column 1: interjection without a final; not animated");
}

// A stand-in dictionary: the word table is tested without the Unihan file.
const HanziDictionary kSmallDictionary(
    {
        {U'吃', "chī"},
        {U'饭', "fàn"},
        {U'银', "yín"},
        {U'行', "xíng háng"},
        {U'睡', "shuì"},
        {U'觉', "jué jiào"},
        {U'得', "dé de"},
        {U'嗯', "ń"},
    },
    {{U"银行", "yin2 hang2"}, {U"睡觉", "shui4 jiao4"}, {U"觉得", "jue2 de5"}});

TEST(FrontEnd, HanziRunGivesOneSyllablePerCharacter) {
  const auto syllables = parse_ok("吃饭", &kSmallDictionary);
  ASSERT_EQ(syllables.size(), 2u);
  EXPECT_EQ(to_tone_numbered(syllables), "chi1 fan4");
  EXPECT_EQ(syllables[0].source, "吃");
  EXPECT_EQ(syllables[1].column, 2u);
  EXPECT_EQ(syllables[0].phonemes, (Phonemes{"ch", "iii"}));
  EXPECT_EQ(syllables[1].phonemes, (Phonemes{"f", "a", "n"}));
}

TEST(FrontEnd, WordTableOverridesTheFirstReading) {
  EXPECT_EQ(pinyin_of("行", &kSmallDictionary), "xing2");
  EXPECT_EQ(pinyin_of("银行", &kSmallDictionary), "yin2 hang2");
  EXPECT_EQ(pinyin_of("睡觉", &kSmallDictionary), "shui4 jiao4");
  EXPECT_EQ(pinyin_of("觉得", &kSmallDictionary), "jue2 de5");
  EXPECT_EQ(pinyin_of("睡觉觉得", &kSmallDictionary), "shui4 jiao4 jue2 de5");
  const auto syllables = parse_ok("吃 银行", &kSmallDictionary);
  ASSERT_EQ(syllables.size(), 3u);
  EXPECT_EQ(syllables[2].source, "行");
  EXPECT_EQ(syllables[2].column, 4u);
}

TEST(FrontEnd, CharacterWithAnInterjectionReadingIsAnError) {
  const TextError e = parse_error("吃嗯", &kSmallDictionary);
  EXPECT_EQ(e.token, "嗯");
  EXPECT_EQ(e.column, 2u);
  EXPECT_EQ(e.message, "read \"ń\": interjection without a final; not animated");
}

TEST(FrontEnd, ToToneNumberedJoinsPinyinWithSpaces) {
  EXPECT_EQ(to_tone_numbered(std::vector<Syllable>{}), "");
  EXPECT_EQ(pinyin_of("yī wǔ yuè jué lǜ nǚ lüè ér"), "yi1 wu3 yue4 jue2 lv4 nv3 lve4 er2");
}

using FrontEndWithUnihan = WithUnihan;

TEST_F(FrontEndWithUnihan, MixedHanziAndPinyin) {
  const auto syllables = parse_ok("你好 ma5", unihan_);
  ASSERT_EQ(syllables.size(), 3u);
  EXPECT_EQ(to_tone_numbered(syllables), "ni3 hao3 ma5");
  EXPECT_EQ(syllables[0].source, "你");
  EXPECT_EQ(syllables[2].source, "ma5");
  EXPECT_EQ(syllables[2].column, 4u);
  EXPECT_EQ(pinyin_of("你好ma5", unihan_), "ni3 hao3 ma5");
}

TEST_F(FrontEndWithUnihan, ChiFanIsChi1Fan4) {
  EXPECT_EQ(pinyin_of("吃饭", unihan_), "chi1 fan4");
  EXPECT_EQ(pinyin_of("知", unihan_), "zhi1");
}

TEST_F(FrontEndWithUnihan, PolyphoneWordsComeFromTheWordTable) {
  EXPECT_EQ(pinyin_of("银行", unihan_), "yin2 hang2");
  EXPECT_EQ(pinyin_of("行", unihan_), "xing2");
  EXPECT_EQ(pinyin_of("长城", unihan_), "chang2 cheng2");
  EXPECT_EQ(pinyin_of("长大", unihan_), "zhang3 da4");
  EXPECT_EQ(pinyin_of("重要", unihan_), "zhong4 yao4");
  EXPECT_EQ(pinyin_of("音乐", unihan_), "yin1 yue4");
  EXPECT_EQ(pinyin_of("睡觉", unihan_), "shui4 jiao4");
  EXPECT_EQ(pinyin_of("我觉得", unihan_), "wo3 jue2 de5");
  EXPECT_EQ(pinyin_of("差不多", unihan_), "cha4 bu5 duo1");
}

// The readings issue 20 found wrong, and the neutral tones of common words (docs/readings.md).
TEST_F(FrontEndWithUnihan, WordsAreReadByTheDictionaryWithTheirNeutralTones) {
  EXPECT_EQ(pinyin_of("长度", unihan_), "chang2 du4");
  EXPECT_EQ(pinyin_of("重复", unihan_), "chong2 fu4");
  EXPECT_EQ(pinyin_of("首都", unihan_), "shou3 du1");
  EXPECT_EQ(pinyin_of("扫地", unihan_), "sao3 di4");
  EXPECT_EQ(pinyin_of("弟弟 哥哥 姐姐 妹妹", unihan_), "di4 di5 ge1 ge5 jie3 jie5 mei4 mei5");
  EXPECT_EQ(pinyin_of("认识 喜欢 知识", unihan_), "ren4 shi5 xi3 huan5 zhi1 shi5");
  EXPECT_EQ(pinyin_of("研究", unihan_), "yan2 jiu1") << "the mainland's tone, not terra_pinyin's jiù";
}

using FrontEndWithCedict = WithCedict;

// The readings docs/readings.md names wrong for the mainland standard that CC-CEDICT corrects, and terra_pinyin's
// readings it keeps (issue 20).
TEST_F(FrontEndWithCedict, CedictCorrectsTerraPinyinsColloquialAndTaiwanReadings) {
  EXPECT_EQ(pinyin_of("似乎", unihan_), "si4 hu1") << "s, not sh: the pair the therapy is about";
  EXPECT_EQ(pinyin_of("类似", unihan_), "lei4 si4");
  EXPECT_EQ(pinyin_of("行业", unihan_), "hang2 ye4") << "a word terra_pinyin does not have";
  EXPECT_EQ(pinyin_of("血液 鲜血", unihan_), "xue4 ye4 xian1 xue4");
  EXPECT_EQ(pinyin_of("角色", unihan_), "jue2 se4");
  EXPECT_EQ(pinyin_of("建筑 应用 成绩 干净", unihan_), "jian4 zhu4 ying4 yong4 cheng2 ji4 gan1 jing4");
  EXPECT_EQ(pinyin_of("长度 银行 一个 差不多", unihan_), "chang2 du4 yin2 hang2 yi2 ge4 cha4 bu5 duo1");
}

using FrontEndWithPhrases = WithPhrases;

// The readings docs/readings.md named wrong that npm pinyin's phrases correct (issue 20): of two words both
// dictionaries list, the one the third list gives; a word only it lists.
TEST_F(FrontEndWithPhrases, PhrasesPickTheWordAndAddWords) {
  EXPECT_EQ(pinyin_of("便宜 大夫", unihan_), "pian2 yi5 dai4 fu5") << "not biàn yí, dà fū";
  EXPECT_EQ(pinyin_of("长剑", unihan_), "chang2 jian4") << "not 长 alone, zhǎng";
  EXPECT_EQ(pinyin_of("馒头", unihan_), "man2 tou5") << "neutral in two of the three word lists";
  EXPECT_EQ(pinyin_of("丈夫 衣服", unihan_), "zhang4 fu5 yi1 fu5") << "the phrases' full tones are no vote";
}

// The words terra_pinyin reads when CC-CEDICT is left out (its file absent: default_hanzi_dictionary's fallback).
TEST(FrontEndWithoutCedict, TerraPinyinAloneKeepsItsReadings) {
  const auto alone = HanziDictionary::load({});
  ASSERT_TRUE(alone) << alone.error();
  EXPECT_EQ(alone->cedict_words(), 0u);
  EXPECT_EQ(pinyin_of("似乎", &*alone), "shi4 hu1");
  EXPECT_EQ(pinyin_of("行业", &*alone), "xing2 ye4") << "not a terra_pinyin word: each character's own reading";
  EXPECT_EQ(pinyin_of("长度", &*alone), "chang2 du4");
}

TEST_F(FrontEndWithUnihan, YiAndBuTakeTheirToneSandhiOutsideDictionaryWords) {
  EXPECT_EQ(pinyin_of("一些", unihan_), "yi4 xie1");
  EXPECT_EQ(pinyin_of("一次", unihan_), "yi2 ci4");
  EXPECT_EQ(pinyin_of("不会", unihan_), "bu2 hui4");
  EXPECT_EQ(pinyin_of("不吃", unihan_), "bu4 chi1");
  EXPECT_EQ(pinyin_of("第一", unihan_), "di4 yi1");
  EXPECT_EQ(pinyin_of("一", unihan_), "yi1");
  EXPECT_EQ(pinyin_of("yi1 ci4"), "yi1 ci4") << "typed pinyin is read as typed";
}

TEST_F(FrontEndWithUnihan, ZhiAfterANumeralIsTheMeasureWord) {
  EXPECT_EQ(pinyin_of("一只", unihan_), "yi4 zhi1") << "一 before a first tone is yì";
  EXPECT_EQ(pinyin_of("两只手 三只猫 几只", unihan_), "liang3 zhi1 shou3 san1 zhi1 mao1 ji3 zhi1");
  EXPECT_EQ(pinyin_of("只", unihan_), "zhi3");
  EXPECT_EQ(pinyin_of("我只", unihan_), "wo3 zhi3");
  EXPECT_EQ(pinyin_of("一只要", unihan_), "yi4 zhi3 yao4") << "只要 is a dictionary word";
}

TEST_F(FrontEndWithUnihan, StandaloneDeAndLeAreNeutral) {
  EXPECT_EQ(pinyin_of("我的", unihan_), "wo3 de5");
  EXPECT_EQ(pinyin_of("吃了", unihan_), "chi1 le5");
  EXPECT_EQ(pinyin_of("了解", unihan_), "liao3 jie3");
}

TEST_F(FrontEndWithUnihan, UnknownCharacterErrorNamesCharacterAndColumn) {
  // U+3402 is a Hanzi with no kMandarin reading.
  EXPECT_EQ(format_error(parse_error("zhī 㐂", unihan_)), "text: \"㐂\" at column 5: no Mandarin reading in Unihan");
}

TEST_F(FrontEndWithUnihan, DefaultDictionaryIsUsedForHanzi) {
  const auto syllables = parse_text("知 zhī 吃");
  ASSERT_TRUE(syllables) << format_error(syllables.error());
  EXPECT_EQ(to_tone_numbered(*syllables), "zhi1 zhi1 chi1");
}

TEST(FrontEnd, DefaultOverloadReadsPinyinWithoutUnihan) {
  const auto syllables = parse_text("zhī chī");
  ASSERT_TRUE(syllables) << format_error(syllables.error());
  EXPECT_EQ(to_tone_numbered(*syllables), "zhi1 chi1");
}

}  // namespace
}  // namespace fayin::text
