#pragma once
// A text that a request names (a record's target, a drill item, a perception test's item): pinyin with marks or
// numbers, or Hanzi, read by the front end and stored tone-numbered ("zhi1 shi4"), and, when it was written in
// Hanzi, as it was written ("知道"), since the pinyin alone does not say which characters were meant.
#include <cstddef>
#include <expected>
#include <string>
#include <string_view>

namespace fayin::text {

struct FieldText {
  std::string tone_numbered;
  std::size_t syllables = 0;
  std::string hanzi;  // the input without its surrounding white space when a syllable of it is a Hanzi, else ""
};

// input through the front end, tone-numbered: at most max_bytes as given and as tone-numbered, at least one
// syllable. Else the message, which names field and carries the front end's ("target: text: \"zhx1\" at column 1:
// not a Mandarin syllable").
std::expected<FieldText, std::string> tone_numbered_field(std::string_view field, std::string_view input, std::size_t max_bytes);

}  // namespace fayin::text
