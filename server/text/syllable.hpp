#pragma once
// One Mandarin syllable as the front end delivers it: where it came from, its initial and final, its
// tone, and the phoneme segments that synthesis animates.
#include <cstddef>
#include <string>
#include <vector>

namespace fayin::text {

struct Syllable {
  std::string source;                 // the token as written: "zhī", "zhi1", "知"
  std::size_t column = 0;             // 1-based position of the token's first character (code point) in the input
  std::string pinyin;                 // normalized, tone-numbered ASCII with v for ü: "zhi1", "lv4", "ma5"
  std::string initial;                // one of the 21 initials ("b" ... "s"), empty for a zero initial
  std::string final_name;             // canonical final: "a" "ia" "iou" "uei" "uen" "ü" "üe" "-i[ɿ]" "-i[ʅ]" "ê" ...
  int tone = 5;                       // 1-4, 5 = neutral
  std::vector<std::string> phonemes;  // initial (if any) then the final's segments, as phoneme ids
};

}  // namespace fayin::text
