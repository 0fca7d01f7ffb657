#pragma once
// The tone sandhi of 一 and 不, as a character is spoken before the next syllable (docs/readings.md, step 5).
#include <optional>
#include <string_view>

namespace fayin::text {

// The syllable `character` is spoken as when `next_tone` follows and `before` precedes it (U'\0' when nothing
// does), or nullopt when it keeps its own reading: 不 before a fourth tone is bú; 一 before a fourth tone is yí,
// before a first, second or third yì, and keeps yī after 第 (an ordinal) or before a neutral syllable.
std::optional<std::string_view> yi_bu_sandhi(char32_t character, char32_t before, int next_tone);

}  // namespace fayin::text
