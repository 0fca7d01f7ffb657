#include "text/field_text.hpp"

#include "text/front_end.hpp"
#include "text/text_error.hpp"

namespace fayin::text {

std::expected<FieldText, std::string> tone_numbered_field(std::string_view field, std::string_view input, std::size_t max_bytes) {
  const std::string name(field);
  if (input.size() > max_bytes)
    return std::unexpected(name + ": " + std::to_string(input.size()) + " bytes, at most " + std::to_string(max_bytes) + " are allowed");
  auto syllables = parse_text(input);
  if (!syllables) return std::unexpected(name + ": " + format_error(syllables.error()));
  if (syllables->empty()) return std::unexpected(name + ": no syllables");
  FieldText parsed{to_tone_numbered(*syllables), syllables->size()};
  if (parsed.tone_numbered.size() > max_bytes)
    return std::unexpected(name + ": " + std::to_string(parsed.tone_numbered.size()) + " bytes tone-numbered, at most " +
                           std::to_string(max_bytes) + " are allowed");
  return parsed;
}

}  // namespace fayin::text
