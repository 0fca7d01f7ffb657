#include "text/field_text.hpp"

#include <algorithm>

#include "text/front_end.hpp"
#include "text/hanzi.hpp"
#include "text/text_error.hpp"
#include "text/utf8.hpp"

namespace fayin::text {
namespace {

// Whether the front end read a syllable from a character (its source is the Hanzi) rather than from pinyin.
bool read_from_hanzi(const Syllable& s) {
  const auto code_points = decode_utf8(s.source);
  return code_points && !code_points->empty() && is_hanzi(code_points->front().value);
}

// input without the white space (ASCII, and the ideographic space of a Chinese keyboard) around it.
std::string trimmed(std::string_view input) {
  const auto code_points = decode_utf8(input);
  if (!code_points) return std::string(input);
  const auto first = std::find_if_not(code_points->begin(), code_points->end(), [](const CodePoint& c) { return is_field_blank(c.value); });
  if (first == code_points->end()) return "";
  const auto last =
      std::find_if_not(code_points->rbegin(), code_points->rend(), [](const CodePoint& c) { return is_field_blank(c.value); });
  const std::size_t end = last->byte_offset + last->byte_length;
  return std::string(input.substr(first->byte_offset, end - first->byte_offset));
}

}  // namespace

std::expected<FieldText, std::string> tone_numbered_field(std::string_view field, std::string_view input, std::size_t max_bytes) {
  const std::string name(field);
  if (input.size() > max_bytes)
    return std::unexpected(name + ": " + std::to_string(input.size()) + " bytes, at most " + std::to_string(max_bytes) + " are allowed");
  auto syllables = parse_text(input);
  if (!syllables) return std::unexpected(name + ": " + format_error(syllables.error()));
  if (syllables->empty()) return std::unexpected(name + ": no syllables");
  FieldText parsed{to_tone_numbered(*syllables), syllables->size(), {}};
  if (parsed.tone_numbered.size() > max_bytes)
    return std::unexpected(name + ": " + std::to_string(parsed.tone_numbered.size()) + " bytes tone-numbered, at most " +
                           std::to_string(max_bytes) + " are allowed");
  if (std::any_of(syllables->begin(), syllables->end(), read_from_hanzi)) parsed.hanzi = trimmed(input);
  return parsed;
}

}  // namespace fayin::text
