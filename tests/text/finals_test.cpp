#include "text/finals.hpp"
#include "support/paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "text/phoneme.hpp"

namespace fayin::text {
namespace {

std::vector<std::string> split_spaces(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  for (std::string word; in >> word;) out.push_back(word);
  return out;
}

struct Expected {
  std::string_view letters;
  std::string_view initial;
  std::string_view final_name;
  std::string_view pinyin;
};

void expect_decomposes(const Expected& e) {
  const auto d = decompose(e.letters);
  ASSERT_TRUE(d) << e.letters << ": " << d.error();
  EXPECT_EQ(d->initial, e.initial) << e.letters;
  EXPECT_EQ(d->final->name, e.final_name) << e.letters;
  EXPECT_EQ(d->pinyin, e.pinyin) << e.letters;
}

TEST(Finals, InventoryIsTwentyOneInitialsAndThirtyNineFinals) {
  EXPECT_EQ(initials().size(), 21u);
  EXPECT_EQ(finals().size(), 39u);
  std::set<std::string_view> names;
  for (const Final& f : finals()) names.insert(f.name);
  EXPECT_EQ(names.size(), 39u) << "final names are unique";
  for (std::string_view name : {"-i[ɿ]", "-i[ʅ]", "ê", "ü", "üe", "üan", "ün", "er", "ueng", "iong"}) {
    EXPECT_NE(find_final(name), nullptr) << name;
  }
  EXPECT_EQ(find_final("iu"), nullptr) << "contracted spellings are not final names";
}

TEST(Finals, EverySegmentIsAPhonemeOfTheInventory) {
  for (std::string_view initial : initials()) {
    const Phoneme* p = find_phoneme(initial);
    ASSERT_NE(p, nullptr) << initial;
    EXPECT_NE(p->manner, Manner::vowel) << initial;
  }
  for (const Final& f : finals()) {
    const auto segments = split_spaces(f.phonemes);
    EXPECT_FALSE(segments.empty()) << f.name;
    for (const std::string& id : segments) EXPECT_NE(find_phoneme(id), nullptr) << f.name << ": " << id;
  }
}

TEST(Finals, PhonemesMatchTheReferenceTable) {
  const std::filesystem::path tsv = std::filesystem::path(::fayin::testing::shared_dir()) / "reference/mandarin_finals.tsv";
  if (!std::filesystem::exists(tsv)) GTEST_SKIP() << "needs " << tsv.string();
  std::ifstream in(tsv);
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line.starts_with('#')) continue;
    std::istringstream fields(line);
    std::string name, spellings, phonemes;
    std::getline(fields, name, '\t');
    std::getline(fields, spellings, '\t');
    std::getline(fields, phonemes, '\t');
    if (name == "-i(front)") name = "-i[ɿ]";
    if (name == "-i(back)") name = "-i[ʅ]";
    const Final* f = find_final(name);
    ASSERT_NE(f, nullptr) << name;
    EXPECT_EQ(f->phonemes, phonemes) << name;
    ++rows;
  }
  EXPECT_EQ(rows, 39);
}

TEST(Decompose, TakesTheLongestInitialFirst) {
  expect_decomposes({"zhi", "zh", "-i[ʅ]", "zhi"});
  expect_decomposes({"chang", "ch", "ang", "chang"});
  expect_decomposes({"shuang", "sh", "uang", "shuang"});
  expect_decomposes({"zan", "z", "an", "zan"});
  expect_decomposes({"sa", "s", "a", "sa"});
}

TEST(Decompose, YAndWSpellingsNameIUAndUmlautFinals) {
  const Expected cases[] = {
      {"yi", "", "i", "yi"},       {"ya", "", "ia", "ya"},       {"ye", "", "ie", "ye"},       {"yao", "", "iao", "yao"},
      {"you", "", "iou", "you"},   {"yan", "", "ian", "yan"},    {"yin", "", "in", "yin"},     {"yang", "", "iang", "yang"},
      {"ying", "", "ing", "ying"}, {"yong", "", "iong", "yong"}, {"yu", "", "ü", "yu"},        {"yue", "", "üe", "yue"},
      {"yuan", "", "üan", "yuan"}, {"yun", "", "ün", "yun"},     {"wu", "", "u", "wu"},        {"wa", "", "ua", "wa"},
      {"wo", "", "uo", "wo"},      {"wai", "", "uai", "wai"},    {"wei", "", "uei", "wei"},    {"wan", "", "uan", "wan"},
      {"wen", "", "uen", "wen"},   {"wang", "", "uang", "wang"}, {"weng", "", "ueng", "weng"},
  };
  for (const Expected& e : cases) expect_decomposes(e);
}

TEST(Decompose, ContractedFinalsAreExpanded) {
  expect_decomposes({"liu", "l", "iou", "liu"});
  expect_decomposes({"jiu", "j", "iou", "jiu"});
  expect_decomposes({"gui", "g", "uei", "gui"});
  expect_decomposes({"dui", "d", "uei", "dui"});
  expect_decomposes({"dun", "d", "uen", "dun"});
  expect_decomposes({"lun", "l", "uen", "lun"});
  expect_decomposes({"jun", "j", "ün", "jun"});
  expect_decomposes({"qun", "q", "ün", "qun"});
  expect_decomposes({"xun", "x", "ün", "xun"});
  expect_decomposes({"yun", "", "ün", "yun"});
}

TEST(Decompose, UAfterJQXIsUmlautAndIsWrittenU) {
  expect_decomposes({"ju", "j", "ü", "ju"});
  expect_decomposes({"que", "q", "üe", "que"});
  expect_decomposes({"xuan", "x", "üan", "xuan"});
  expect_decomposes({"jue", "j", "üe", "jue"});
  expect_decomposes({"jv", "j", "ü", "ju"});
  expect_decomposes({"lv", "l", "ü", "lv"});
  expect_decomposes({"nv", "n", "ü", "nv"});
  expect_decomposes({"lve", "l", "üe", "lve"});
  expect_decomposes({"nue", "n", "üe", "nve"});
  expect_decomposes({"lu", "l", "u", "lu"});
}

TEST(Decompose, IAfterSibilantsIsApical) {
  for (std::string_view s : {"zi", "ci", "si"}) {
    const auto d = decompose(s);
    ASSERT_TRUE(d) << s;
    EXPECT_EQ(d->final->name, "-i[ɿ]") << s;
    EXPECT_EQ(d->final->phonemes, "ii") << s;
  }
  for (std::string_view s : {"zhi", "chi", "shi", "ri"}) {
    const auto d = decompose(s);
    ASSERT_TRUE(d) << s;
    EXPECT_EQ(d->final->name, "-i[ʅ]") << s;
    EXPECT_EQ(d->final->phonemes, "iii") << s;
  }
  for (std::string_view s : {"ji", "qi", "xi", "li", "bi", "di"}) {
    const auto d = decompose(s);
    ASSERT_TRUE(d) << s;
    EXPECT_EQ(d->final->name, "i") << s;
  }
}

// Final::initials is the syllable table: every pair it lists decomposes into that final, and a pair
// it does not list either fails or is the spelling of another final (zi is -i[ɿ], ju is ü).
TEST(Decompose, InitialFinalPairsFollowTheSyllableTable) {
  int syllables = 0;
  for (std::string_view initial : initials()) {
    for (const Final& f : finals()) {
      if (f.spelled.empty()) continue;
      const std::string letters = std::string(initial) + std::string(f.spelled);
      const auto d = decompose(letters);
      const auto listed = split_spaces(f.initials);
      if (std::ranges::find(listed, std::string(initial)) != listed.end()) {
        ASSERT_TRUE(d) << letters << ": " << d.error();
        EXPECT_EQ(d->final, &f) << letters;
        EXPECT_EQ(d->initial, initial) << letters;
        ++syllables;
        continue;
      }
      if (d) { EXPECT_NE(d->final, &f) << letters << " is not in the table but decomposed into " << f.name; }
    }
  }
  EXPECT_GT(syllables, 350);
}

// The final o after b p m f is phonetically [uo]; fayin keeps the table's single phoneme o.
TEST(Decompose, OAfterLabialsIsTheFinalO) {
  for (std::string_view s : {"bo", "po", "mo", "fo"}) {
    const auto d = decompose(s);
    ASSERT_TRUE(d) << s;
    EXPECT_EQ(d->final->name, "o") << s;
    EXPECT_EQ(d->final->phonemes, "o") << s;
  }
  expect_decomposes({"duo", "d", "uo", "duo"});
}

TEST(Decompose, ErAndEhStandAlone) {
  expect_decomposes({"er", "", "er", "er"});
  expect_decomposes({"ê", "", "ê", "eh"});
  expect_decomposes({"eh", "", "ê", "eh"});
}

// The paper's drills write finals alone ("a o e i u", "u/ü"); they read as the y/w syllable.
TEST(Decompose, BareFinalsReadAsTheirYWSyllable) {
  expect_decomposes({"i", "", "i", "yi"});
  expect_decomposes({"u", "", "u", "wu"});
  expect_decomposes({"v", "", "ü", "yu"});
  expect_decomposes({"ian", "", "ian", "yan"});
  expect_decomposes({"iou", "", "iou", "you"});
  expect_decomposes({"uen", "", "uen", "wen"});
  expect_decomposes({"a", "", "a", "a"});
}

// Documented choice: bare-nasal interjections and yo are not animated (no final among the 39).
TEST(Decompose, InterjectionsAreRejectedWithAReason) {
  for (std::string_view s : {"m", "n", "hm", "ng", "hng", "yo"}) {
    const auto d = decompose(s);
    ASSERT_FALSE(d) << s;
    EXPECT_NE(d.error().find("interjection"), std::string::npos) << s << ": " << d.error();
    EXPECT_NE(d.error().find("not animated"), std::string::npos) << s << ": " << d.error();
  }
}

// Documented choice: Unihan's one wòng is the zero-initial ueng, written weng.
TEST(Decompose, WongIsReadAsWeng) { expect_decomposes({"wong", "", "ueng", "weng"}); }

TEST(Decompose, SyllablesMandarinLacksAreRejected) {
  for (std::string_view s : {"",   "zhx", "nihao", "gi", "ki", "ja",  "qu1", "zhia", "dv",  "gv",    "buo",  "lvan", "zhong2", "yiu",
                             "ui", "iu",  "b",     "zh", "x",  "bua", "fi",  "fong", "tiu", "shong", "jong", "ra",   "ger",    "zhê"}) {
    const auto d = decompose(s);
    ASSERT_FALSE(d) << "\"" << s << "\" decomposed into " << d->pinyin;
    EXPECT_TRUE(d.error().starts_with("not a Mandarin syllable")) << s << ": " << d.error();
  }
}

}  // namespace
}  // namespace fayin::text
