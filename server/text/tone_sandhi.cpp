#include "text/tone_sandhi.hpp"

namespace fayin::text {

std::optional<std::string_view> yi_bu_sandhi(char32_t character, char32_t before, int next_tone) {
  if (character == U'不') return next_tone == 4 ? std::optional<std::string_view>("bu2") : std::nullopt;
  if (character != U'一' || before == U'第' || next_tone == 5) return std::nullopt;
  return next_tone == 4 ? "yi2" : "yi4";
}

}  // namespace fayin::text
