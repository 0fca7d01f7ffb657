// The paper's texts for practice (§2, §5): the fallible texts of Tables 1 and 3, grouped as the paper groups
// them (finals, initials, retroflex initials), and the ten confusable pairs of Table 2 with the discrimination
// rate the paper measured, and common words that contain them. Plain data; every text parses with the front end
// (tests/text/library_test.cpp).
#pragma once

#include <span>
#include <string_view>

namespace fayin::text {

struct ConfusablePair {
  std::string_view id;  // "zi-zhi": ASCII, for URLs
  std::string_view a;   // as the paper writes it, tone marks included
  std::string_view b;
  std::string_view contrast;          // what differs, in English
  double paper_discrimination = 0.0;  // Table 2's rate over its raters, 0..1
};

struct TextGroup {
  std::string_view id;  // "finals", "initials", "retroflex"
  std::string_view name_en;
  std::string_view name_zh;
  std::span<const std::string_view> texts;
};

// A common word for practice that holds fallible texts (§2's corpus had "common words, such as 阿姨, 弟弟,
// 洗衣机"): the word in pinyin (what is synthesized: no polyphone is left to the Hanzi reading) and Hanzi, and
// which of fallible_text_groups()' texts occur in it: a text of the finals group where a syllable has that
// final (mā ma holds a), any other where a syllable has its initial and final (lǎo shī holds shī); tones aside.
struct CommonWord {
  std::string_view text;                       // "lǎo shī"
  std::string_view hanzi;                      // "老师"
  std::string_view english;                    // "teacher"
  std::span<const std::string_view> contains;  // {"shī"}
};

std::span<const ConfusablePair> confusable_pairs();
std::span<const TextGroup> fallible_text_groups();
std::span<const CommonWord> common_words();

}  // namespace fayin::text
