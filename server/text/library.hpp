// The paper's texts for practice (§2, §5): the fallible texts of Tables 1 and 3, grouped as the paper groups
// them (finals, initials, retroflex initials), and the ten confusable pairs of Table 2 with the discrimination
// rate the paper measured. Plain data; every text parses with the front end (tests/text/library_test.cpp).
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

std::span<const ConfusablePair> confusable_pairs();
std::span<const TextGroup> fallible_text_groups();

}  // namespace fayin::text
