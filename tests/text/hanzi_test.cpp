#include "text/hanzi.hpp"

#include <bzlib.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "text/finals.hpp"
#include "text/pinyin.hpp"
#include "unihan_fixture.hpp"

namespace fayin::text {
namespace {

std::string bzip2(std::string_view text) {
  std::string out(text.size() + text.size() / 100 + 600, '\0');
  auto length = static_cast<unsigned int>(out.size());
  std::string in(text);
  const int status = BZ2_bzBuffToBuffCompress(out.data(), &length, in.data(), static_cast<unsigned int>(in.size()), 9, 0, 0);
  EXPECT_EQ(status, BZ_OK);
  out.resize(length);
  return out;
}

std::filesystem::path write_temp(std::string_view name, std::string_view bytes) {
  // The test's name and the process id, as support/temp_dir's: ctest runs tests in parallel processes, and gtest's
  // random seed, which named it before, is the same for two tests started in the same millisecond.
  const auto path =
      std::filesystem::temp_directory_path() /
      (std::string(name) + "." + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "." + std::to_string(::getpid()));
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::vector<std::string> split_spaces(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  for (std::string word; in >> word;) out.push_back(word);
  return out;
}

TEST(HanziDictionary, MissingFileIsAnErrorNamingIt) {
  const auto loaded = HanziDictionary::load_unihan("/nonexistent/Unihan_Readings.txt.bz2");
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error(), "unihan: /nonexistent/Unihan_Readings.txt.bz2: No such file or directory");
}

TEST(HanziDictionary, FileThatIsNotBzip2IsAnError) {
  const auto path = write_temp("fayin_not_bzip2", "U+77E5\tkMandarin\tzhī\n");
  const auto loaded = HanziDictionary::load_unihan(path);
  std::filesystem::remove(path);
  ASSERT_FALSE(loaded);
  EXPECT_NE(loaded.error().find("bzip2 error"), std::string::npos) << loaded.error();
}

TEST(HanziDictionary, ReadsConcatenatedStreamsCrlfAndALastLineWithoutNewline) {
  const std::string bytes =
      bzip2("# comment\nU+77E5\tkMandarin\tzhī\nU+77E5\tkDefinition\tknow\n") + bzip2("U+5730\tkMandarin\tde dì\r\nU+5403\tkMandarin\tchī");
  const auto path = write_temp("fayin_two_streams", bytes);
  const auto loaded = HanziDictionary::load_unihan(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(loaded) << loaded.error();
  ASSERT_EQ(loaded->entries().size(), 3u);
  EXPECT_EQ(loaded->reading(U'知'), "zhī");
  EXPECT_EQ(loaded->reading(U'地'), "de");
  EXPECT_EQ(loaded->readings(U'地'), "de dì");
  EXPECT_EQ(loaded->reading(U'吃'), "chī");
  EXPECT_EQ(loaded->reading(U'饭'), std::nullopt);
}

TEST(HanziDictionary, FileWithoutMandarinReadingsIsAnError) {
  const auto path = write_temp("fayin_no_mandarin", bzip2("U+77E5\tkDefinition\tknow\n"));
  const auto loaded = HanziDictionary::load_unihan(path);
  std::filesystem::remove(path);
  ASSERT_FALSE(loaded);
  EXPECT_NE(loaded.error().find("no kMandarin readings"), std::string::npos) << loaded.error();
}

TEST(HanziDictionary, EntriesAreSortedAndAFirstDuplicateWins) {
  const HanziDictionary d({{U'饭', "fàn"}, {U'吃', "chī"}, {U'饭', "fān"}});
  ASSERT_EQ(d.entries().size(), 2u);
  EXPECT_LT(d.entries()[0].code_point, d.entries()[1].code_point);
  EXPECT_EQ(d.reading(U'饭'), "fàn");
}

TEST(HanziDictionary, IsHanziCoversTheIdeographBlocksOnly) {
  for (char32_t c : {U'知', U'〇', U'㐂', U'𥦷', U'龘', U'\uF900'}) EXPECT_TRUE(is_hanzi(c)) << std::hex << +c;
  for (char32_t c : {U'a', U'あ', U'，', U'ü', U'한'}) EXPECT_FALSE(is_hanzi(c)) << std::hex << +c;
}

TEST(HanziDictionary, LongestWordWinsAndAWordListedTwiceKeepsItsFirstReading) {
  const HanziDictionary d({{U'差', "chà"}}, {{U"差不多", "cha4 bu5 duo1"}, {U"差不", "cha1 bu4"}, {U"差不多", "cha1 bu4 duo1"}});
  ASSERT_EQ(d.words().size(), 2u);
  const auto* word = d.longest_word(U"差不多了");
  ASSERT_NE(word, nullptr);
  EXPECT_EQ(word->pinyin, "cha4 bu5 duo1");
  EXPECT_EQ(d.longest_word(U"差不")->pinyin, "cha1 bu4");
  EXPECT_EQ(d.longest_word(U"差"), nullptr);
  EXPECT_EQ(d.longest_word(U""), nullptr);
}

TEST(HanziDictionary, MissingWordFileIsAnErrorNamingIt) {
  const auto loaded = HanziDictionary::load({.words = "/nonexistent/terra_pinyin.dict.yaml"});
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error(), "words: /nonexistent/terra_pinyin.dict.yaml: No such file or directory");
}

// A word file in terra_pinyin's format: traditional characters mapped to simplified, Taiwan's tones to the
// standard's, 儿 of an r-coloured word read er, lines that are not words skipped.
TEST(HanziDictionary, WordsAreSimplifiedAndReadAsTheStandardListsThem) {
  ASSERT_TRUE(std::filesystem::exists(kUnihanVariantsPath)) << "needs " << kUnihanVariantsPath << " (Debian package unicode-data)";
  const auto path =
      write_temp("fayin_words.dict.yaml",
                 "---\nname: test\n...\n\n長度\tchang2 du4\n研究\tyan2 jiu4\n這兒\tzhe4 r5\n喜歡\txi3 huan1\n喜歡\txi3 huan5\n"
                 "知\tzhi1\n# a comment\t\n三個字\tsan1 ge4\nabc\tsan1 ge4\n");
  const auto loaded = HanziDictionary::load({.words = path});
  std::filesystem::remove(path);
  ASSERT_TRUE(loaded) << loaded.error();
  ASSERT_EQ(loaded->words().size(), 4u);
  EXPECT_EQ(loaded->longest_word(U"长度")->pinyin, "chang2 du4");
  EXPECT_EQ(loaded->longest_word(U"研究")->pinyin, "yan2 jiu1") << "the standard lists 究 jiū only";
  EXPECT_EQ(loaded->longest_word(U"这儿")->pinyin, "zhe4 er5");
  EXPECT_EQ(loaded->longest_word(U"喜欢")->pinyin, "xi3 huan5") << "欢 is spoken huan 252 times, huān 248";
}

// CC-CEDICT corrects terra_pinyin's words as hanzi.hpp says, against the real Unihan standard (docs/readings.md, step 3).
TEST(HanziDictionary, CedictCorrectsTerraPinyinsWordsWhereTheStandardListsItsReading) {
  ASSERT_TRUE(std::filesystem::exists(kUnihanReadingsPath)) << "needs " << kUnihanReadingsPath << " (Debian package unicode-data)";
  const auto terra = write_temp("fayin_words.dict.yaml",
                                "---\nname: test\n...\n"
                                "似乎\tshi4 hu1\n我們\two3 men5\n成績\tcheng2 ji1\n研究\tyan2 jiu4\n關係\tguan1 xi4\n"
                                "時候\tshi2 hou5\n消息\txiao1 xi5\n角色\tjiao3 se4\n便宜\tbian4 yi2\n一個\tyi2 ge4\n明朝\tming2 chao2\n");
  const auto cedict = write_temp("fayin_cedict.js",
                                 "export default {\"似乎\":{\"si4 hu1\":[[1],[]]},\"我们\":{\"wo3 man5\":[[2],[]]},"
                                 "\"成绩\":{\"cheng2 ji4\":[[3],[]]},\"研究\":{\"yan2 jiu4\":[[4],[]]},\"关系\":{\"guan1 xi5\":[[5],[]]},"
                                 "\"时候\":{\"shi2 hou5\":[[6],[]]},\"消息\":{\"xiao1 xi1\":[[7],[]]},\"角色\":{\"jue5 se4\":[[8],[]]},"
                                 "\"便宜\":{\"bian4 yi2\":[[9],[]],\"pian2 yi5\":[[10],[]]},\"一个\":{\"yi1 ge5\":[[11],[]]},"
                                 "\"明朝\":{\"Ming2 chao2\":[[12],[]],\"ming2 zhao1\":[[13],[]]},"
                                 "\"行业\":{\"hang2 ye4\":[[14],[]]},\"一样\":{\"yi1 yang4\":[[15],[]]},\"不要\":{\"bu4 yao4\":[[16],[]]},"
                                 "\"不吃\":{\"bu4 chi1\":[[17],[]]},\"令狐\":{\"Ling2 hu2\":[[18],[]]},\"哈哈\":{\"xx5 xx5\":[[19],[]]}}");
  const auto loaded = HanziDictionary::load({.words = terra, .cedict = cedict});
  const auto alone = HanziDictionary::load({.words = terra});
  std::filesystem::remove(terra);
  std::filesystem::remove(cedict);
  ASSERT_TRUE(loaded) << loaded.error();
  ASSERT_TRUE(alone) << alone.error();
  EXPECT_EQ(loaded->cedict_words(), 16u) << "哈哈's xx5 is not a syllable";
  EXPECT_EQ(alone->cedict_words(), 0u);
  const auto pinyin = [&](std::u32string_view word) {
    const auto* found = loaded->longest_word(word);
    return found != nullptr && found->hanzi == word ? found->pinyin : std::string("(no word)");
  };
  EXPECT_EQ(alone->longest_word(U"似乎")->pinyin, "shi4 hu1") << "terra_pinyin's reading without CC-CEDICT";
  EXPECT_EQ(pinyin(U"似乎"), "si4 hu1") << "other letters the standard lists for 似";
  EXPECT_EQ(pinyin(U"我们"), "wo3 men5") << "the standard lists no man for 们";
  EXPECT_EQ(pinyin(U"成绩"), "cheng2 ji4") << "a full tone the standard lists in place of another";
  EXPECT_EQ(pinyin(U"研究"), "yan2 jiu1") << "jiù is not the standard's, from either dictionary";
  EXPECT_EQ(pinyin(U"关系"), "guan1 xi4") << "neutral in CC-CEDICT only: the full tone";
  EXPECT_EQ(pinyin(U"时候"), "shi2 hou5") << "neutral in both";
  EXPECT_EQ(pinyin(U"消息"), "xiao1 xi1") << "neutral in terra_pinyin only: CC-CEDICT's full tone";
  EXPECT_EQ(pinyin(U"角色"), "jue2 se4") << "CC-CEDICT's letters, neutral in it only: the standard's tone of jue";
  EXPECT_EQ(pinyin(U"便宜"), "bian4 yi2") << "CC-CEDICT's reading closest to terra_pinyin's";
  EXPECT_EQ(pinyin(U"一个"), "yi2 ge4") << "一 keeps terra_pinyin's tone sandhi";
  EXPECT_EQ(pinyin(U"明朝"), "ming2 chao2") << "a name's reading is a reading";
  EXPECT_EQ(pinyin(U"行业"), "hang2 ye4") << "a word only CC-CEDICT lists";
  EXPECT_EQ(pinyin(U"一样"), "yi2 yang4") << "the tone sandhi of 一 inside a word only CC-CEDICT lists";
  EXPECT_EQ(pinyin(U"不要"), "bu2 yao4");
  EXPECT_EQ(pinyin(U"不吃"), "bu4 chi1");
  EXPECT_EQ(pinyin(U"令狐"), "ling2 hu2");
  EXPECT_EQ(pinyin(U"哈哈"), "(no word)");
}

// npm pinyin's phrase dictionary as the third word list (docs/readings.md, step 4a): it decides between two readings
// a dictionary lists, makes a neutral tone one of the other two gives two votes of three, and adds its own words.
TEST(HanziDictionary, PhrasesDecideBetweenReadingsVoteForNeutralTonesAndAddWords) {
  ASSERT_TRUE(std::filesystem::exists(kUnihanReadingsPath)) << "needs " << kUnihanReadingsPath << " (Debian package unicode-data)";
  const auto terra = write_temp("fayin_words.dict.yaml",
                                "---\nname: test\n...\n"
                                "便宜\tbian4 yi2\n便宜\tpian2 yi5\n饅頭\tman2 tou5\n丈夫\tzhang4 fu5\n關係\tguan1 xi4\n");
  const auto cedict = write_temp("fayin_cedict.js",
                                 "export default {\"便宜\":{\"bian4 yi2\":[[1],[]],\"pian2 yi5\":[[2],[]]},"
                                 "\"馒头\":{\"man2 tou2\":[[3],[]]},\"丈夫\":{\"zhang4 fu5\":[[4],[]]},\"关系\":{\"guan1 xi5\":[[5],[]]},"
                                 "\"大夫\":{\"da4 fu1\":[[6],[]],\"dai4 fu5\":[[7],[]]}}");
  const auto phrases = write_temp("fayin_pinyin.js",
                                  "const phrases_dict = {\n"
                                  "    \"便宜\": [[\"pián\"], [\"yí\"]],\n"
                                  "    \"馒头\": [[\"mán\"], [\"tou\"]],\n"
                                  "    \"丈夫\": [[\"zhàng\"], [\"fū\"]],\n"
                                  "    \"关系\": [[\"guān\"], [\"xì\"]],\n"
                                  "    \"大夫\": [[\"dài\"], [\"fū\"]],\n"
                                  "    \"长剑\": [[\"cháng\"], [\"jiàn\"]],\n"
                                  "    \"一样\": [[\"yī\"], [\"yàng\"]],\n"
                                  "    \"研究\": [[\"yán\"], [\"jiù\"]],\n"
                                  "};\n");
  const auto loaded = HanziDictionary::load({.words = terra, .cedict = cedict, .phrases = phrases});
  const auto without = HanziDictionary::load({.words = terra, .cedict = cedict});
  std::filesystem::remove(terra);
  std::filesystem::remove(cedict);
  std::filesystem::remove(phrases);
  ASSERT_TRUE(loaded) << loaded.error();
  ASSERT_TRUE(without) << without.error();
  const auto pinyin = [](const HanziDictionary& d, std::u32string_view word) {
    const auto* found = d.longest_word(word);
    return found != nullptr && found->hanzi == word ? found->pinyin : std::string("(no word)");
  };
  EXPECT_EQ(pinyin(*without, U"便宜"), "bian4 yi2") << "terra_pinyin's first reading";
  EXPECT_EQ(pinyin(*loaded, U"便宜"), "pian2 yi5") << "the letters the phrases give; yi neutral in terra_pinyin and CC-CEDICT";
  EXPECT_EQ(pinyin(*without, U"大夫"), "da4 fu1");
  EXPECT_EQ(pinyin(*loaded, U"大夫"), "dai4 fu5") << "the same, in a word only CC-CEDICT has";
  EXPECT_EQ(pinyin(*without, U"馒头"), "man2 tou2") << "neutral in terra_pinyin only: the full tone";
  EXPECT_EQ(pinyin(*loaded, U"馒头"), "man2 tou5") << "neutral in terra_pinyin and the phrases: two of three";
  EXPECT_EQ(pinyin(*loaded, U"丈夫"), "zhang4 fu5") << "the phrases' full tone is no vote against a neutral one";
  EXPECT_EQ(pinyin(*loaded, U"关系"), "guan1 xi4") << "neutral in CC-CEDICT only: still the full tone";
  EXPECT_EQ(pinyin(*without, U"长剑"), "(no word)");
  EXPECT_EQ(pinyin(*loaded, U"长剑"), "chang2 jian4") << "a word only the phrases list";
  EXPECT_EQ(pinyin(*loaded, U"一样"), "yi2 yang4") << "with the tone sandhi of 一";
  EXPECT_EQ(pinyin(*loaded, U"研究"), "yan2 jiu1") << "checked against the standard, which lists 究 jiū only";
}

TEST(HanziDictionary, UnreadablePhrasesAreAnErrorNamingThem) {
  const auto missing = HanziDictionary::load({.phrases = "/nonexistent/pinyin.js"});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error(), "phrases: /nonexistent/pinyin.js: No such file or directory");
  const auto path = write_temp("fayin_pinyin.js", "const phrases_dict = {\n    \"长\": [[\"cháng\"]],\n};\n");
  const auto empty = HanziDictionary::load({.phrases = path});
  std::filesystem::remove(path);
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error(), "phrases: " + path.string() + ": no words of two or more Hanzi");
}

TEST(HanziDictionary, UnreadableCedictIsAnErrorNamingIt) {
  const auto missing = HanziDictionary::load({.cedict = "/nonexistent/simplified.js"});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error(), "cedict: /nonexistent/simplified.js: No such file or directory");
  const auto path = write_temp("fayin_cedict.js", "export default {\"长\":{\"chang2\":[[1],[]]}}");
  const auto empty = HanziDictionary::load({.cedict = path});
  std::filesystem::remove(path);
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error(), "cedict: " + path.string() + ": no words of two or more Hanzi");
}

using UnihanDictionary = WithUnihan;

TEST_F(UnihanDictionary, HoldsEveryKMandarinCharacter) {
  // Debian 12's unicode-data 15.0 lists 41,419 characters with a kMandarin reading.
  EXPECT_GE(unihan_->entries().size(), 41'000u);
  EXPECT_EQ(unihan_->reading(U'知'), "zhī");
  EXPECT_EQ(unihan_->reading(U'吃'), "chī");
  EXPECT_EQ(unihan_->readings(U'地'), "de dì");
  EXPECT_EQ(unihan_->reading(U'地'), "de");
  EXPECT_EQ(unihan_->reading(U'㐂'), std::nullopt);
  EXPECT_EQ(unihan_->standard_readings(U'长'), "cháng zhǎng");
  EXPECT_EQ(unihan_->readings(U'罗'), "luō");
  EXPECT_EQ(unihan_->reading(U'罗'), "luó") << "the standard reads 罗 luó; kMandarin's luō is only 罗唆";
  EXPECT_GE(unihan_->words().size(), 45'000u);
}

// Target: "well under a second". Bound: 2 s, for a shared two-core build machine.
// Every reading of every character, tone stripped: the reference counts 416 distinct syllables, and
// all decompose except the documented interjections m, n, hm and yo.
TEST_F(UnihanDictionary, EveryDistinctSyllableDecomposesExceptTheDocumentedInterjections) {
  std::set<std::string> distinct;
  std::set<std::string> decomposed;
  std::map<std::string, std::string> excluded;
  for (const auto& entry : unihan_->entries()) {
    for (const std::string& reading : split_spaces(entry.readings)) {
      const auto spelled = normalize_pinyin(reading, 1);
      ASSERT_TRUE(spelled) << format_error(spelled.error());
      distinct.insert(spelled->letters);
      const auto parts = decompose(spelled->letters);
      if (parts) {
        decomposed.insert(spelled->letters);
      } else {
        excluded.emplace(spelled->letters, parts.error());
      }
    }
  }
  std::printf("unihan: %zu distinct syllables, %zu decompose, %zu excluded\n", distinct.size(), decomposed.size(), excluded.size());
  EXPECT_EQ(distinct.size(), 416u);
  EXPECT_GE(decomposed.size(), 400u);
  std::set<std::string> excluded_names;
  for (const auto& [letters, message] : excluded) {
    excluded_names.insert(letters);
    EXPECT_NE(message.find("interjection"), std::string::npos) << letters << ": " << message;
  }
  EXPECT_EQ(excluded_names, (std::set<std::string>{"hm", "m", "n", "yo"}));
}

// The canonical pinyin a syllable reports is itself a spelling of the same syllable (espeak-ng and the
// store read it back).
TEST_F(UnihanDictionary, CanonicalPinyinOfEveryReadingParsesBackToTheSameSyllable) {
  std::size_t checked = 0;
  for (const auto& entry : unihan_->entries()) {
    for (const std::string& reading : split_spaces(entry.readings)) {
      const auto first = parse_pinyin_syllable(reading, 1);
      if (!first) continue;  // the interjections, counted above
      const auto again = parse_pinyin_syllable(first->pinyin, 1);
      ASSERT_TRUE(again) << reading << " -> " << first->pinyin << ": " << format_error(again.error());
      EXPECT_EQ(again->pinyin, first->pinyin) << reading;
      EXPECT_EQ(again->final_name, first->final_name) << reading;
      EXPECT_EQ(again->phonemes, first->phonemes) << reading;
      ++checked;
    }
  }
  EXPECT_GE(checked, 41'000u);
}

}  // namespace
}  // namespace fayin::text
