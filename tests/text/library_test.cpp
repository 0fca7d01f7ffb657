#include "text/library.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace fayin::text
