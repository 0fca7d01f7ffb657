#include "text/hanzi.hpp"

#include <bzlib.h>
#include <gtest/gtest.h>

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
  const auto path = std::filesystem::temp_directory_path() /
                    (std::string(name) + "." + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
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

TEST(HanziDictionary, WordTableIsSmallAndReadsOneSyllablePerCharacter) {
  const auto words = HanziDictionary::words();
  EXPECT_GE(words.size(), 20u);
  EXPECT_LE(words.size(), 40u);
  std::set<std::u32string_view> seen;
  for (const auto& word : words) {
    EXPECT_TRUE(seen.insert(word.hanzi).second) << word.pinyin << " is listed twice";
    const auto syllables = split_spaces(word.pinyin);
    EXPECT_EQ(syllables.size(), word.hanzi.size()) << word.pinyin;
    for (char32_t c : word.hanzi) EXPECT_TRUE(is_hanzi(c)) << word.pinyin;
    for (const std::string& s : syllables) {
      const auto parsed = parse_pinyin_syllable(s, 1);
      ASSERT_TRUE(parsed) << format_error(parsed.error());
      EXPECT_EQ(parsed->pinyin, s) << "the table is written in canonical pinyin";
    }
  }
}

TEST(HanziDictionary, LongestWordWins) {
  const auto* word = HanziDictionary::longest_word(U"差不多了");
  ASSERT_NE(word, nullptr);
  EXPECT_EQ(word->pinyin, "cha4 bu5 duo1");
  EXPECT_EQ(HanziDictionary::longest_word(U"差"), nullptr);
  EXPECT_EQ(HanziDictionary::longest_word(U""), nullptr);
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
