#pragma once
// UTF-8 decoding and encoding for the text front end. Input text is UTF-8; the columns the front end
// reports count code points, except for invalid UTF-8, which can only be located by byte.
#include <algorithm>
#include <cstddef>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::text {

struct CodePoint {
  char32_t value = 0;
  std::size_t byte_offset = 0;  // 0-based offset of its first byte in the decoded string
  std::size_t byte_length = 0;  // 1-4
};

// The code points of `utf8` in order, or the 0-based byte offset of the first byte that does not
// begin a valid sequence. Overlong forms, surrogates (U+D800-DFFF) and values above U+10FFFF are invalid.
std::expected<std::vector<CodePoint>, std::size_t> decode_utf8(std::string_view utf8);

// Appends the UTF-8 encoding of a valid code point to `out`.
void append_utf8(char32_t code_point, std::string& out);

std::string to_utf8(char32_t code_point);

// White space around and between a field's texts: ASCII blanks and the ideographic space of a Chinese keyboard.
// Whether a byte of valid UTF-8 begins a code point (is not a continuation byte 10xxxxxx).
inline bool is_utf8_lead(char byte) { return (static_cast<unsigned char>(byte) & 0xC0) != 0x80; }

// The code points of valid UTF-8, counted by their lead bytes (no decoding).
inline std::size_t utf8_code_points(std::string_view utf8) {
  return static_cast<std::size_t>(std::count_if(utf8.begin(), utf8.end(), is_utf8_lead));
}

inline bool is_field_blank(char32_t c) { return c == U' ' || c == U'\t' || c == U'\n' || c == U'\r' || c == U'\u3000'; }

}  // namespace fayin::text
