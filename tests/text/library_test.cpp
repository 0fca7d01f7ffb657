#include "text/library.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "text/front_end.hpp"

namespace fayin::text {
namespace {

std::vector<std::string> phonemes_of(std::string_view text) {
  auto syllables = parse_text(text, nullptr);
  EXPECT_TRUE(syllables) << text << ": " << (syllables ? "" : format_error(syllables.error()));
  if (!syllables) return {};
  EXPECT_EQ(syllables->size(), 1u) << text;
  return syllables->empty() ? std::vector<std::string>{} : syllables->front().phonemes;
}

TEST(Library, TenPairsOfTable2EachAContrastOfOneSyllable) {
  ASSERT_EQ(confusable_pairs().size(), 10u);
  std::set<std::string_view> ids;
  for (const ConfusablePair& p : confusable_pairs()) {
    EXPECT_TRUE(ids.insert(p.id).second) << p.id;
    EXPECT_NE(phonemes_of(p.a), phonemes_of(p.b)) << p.id;
    EXPECT_GE(p.paper_discrimination, 0.8) << p.id;
    EXPECT_LE(p.paper_discrimination, 1.0) << p.id;
    EXPECT_FALSE(p.contrast.empty()) << p.id;
  }
}

TEST(Library, GroupsHoldTable3TextsOnce) {
  std::set<std::string_view> texts;
  for (const TextGroup& g : fallible_text_groups()) {
    EXPECT_FALSE(g.name_zh.empty()) << g.id;
    for (std::string_view t : g.texts) {
      EXPECT_TRUE(texts.insert(t).second) << t;
      EXPECT_FALSE(phonemes_of(t).empty()) << t;
    }
  }
  EXPECT_EQ(texts.size(), 20u);  // Table 3's 20 texts, its second "u" read as ü
  for (const ConfusablePair& p : confusable_pairs()) {
    EXPECT_TRUE(texts.contains(p.a)) << p.a;
    EXPECT_TRUE(texts.contains(p.b)) << p.b;
  }
}

// Initial and final of each syllable, tone aside: "lao shi" -> {"l|ao", "sh|-i[ʅ]"}.
std::vector<std::string> shapes_of(std::string_view text) {
  auto syllables = parse_text(text, nullptr);
  EXPECT_TRUE(syllables) << text << ": " << (syllables ? "" : format_error(syllables.error()));
  std::vector<std::string> out;
  if (syllables)
    for (const Syllable& s : *syllables) out.push_back(s.initial + "|" + s.final_name);
  return out;
}

TEST(Library, CommonWordsHoldTheFallibleTextsTheySay) {
  std::set<std::string_view> fallible, finals, held;
  for (const TextGroup& g : fallible_text_groups()) {
    fallible.insert(g.texts.begin(), g.texts.end());
    if (g.id == "finals") finals.insert(g.texts.begin(), g.texts.end());
  }
  ASSERT_GE(common_words().size(), 20u);
  for (const CommonWord& w : common_words()) {
    const std::vector<std::string> word = shapes_of(w.text);
    EXPECT_FALSE(w.english.empty()) << w.text;
    ASSERT_FALSE(w.contains.empty()) << w.text;
    for (std::string_view t : w.contains) {
      EXPECT_TRUE(fallible.contains(t)) << w.text << ": " << t << " is not a fallible text";
      // A final is held by any syllable with that final; an initial's text by one with its initial and final.
      const std::string shape = shapes_of(t).at(0);
      const bool final_only = finals.contains(t);
      const auto holds = [&](const std::string& s) {
        return final_only ? s.substr(s.find('|')) == shape.substr(shape.find('|')) : s == shape;
      };
      EXPECT_TRUE(std::any_of(word.begin(), word.end(), holds)) << w.text << " holds no " << t;
      held.insert(t);
    }
    // The Hanzi reads as the pinyin does (tones aside), so what is shown is what is synthesized.
    auto hanzi = parse_text(w.hanzi);
    ASSERT_TRUE(hanzi) << w.hanzi;
    std::vector<std::string> read;
    for (const Syllable& s : *hanzi) read.push_back(s.initial + "|" + s.final_name);
    EXPECT_EQ(read, word) << w.hanzi << " vs " << w.text;
  }
  EXPECT_EQ(held, fallible) << "every fallible text is in some word";
}

}  // namespace
}  // namespace fayin::text
