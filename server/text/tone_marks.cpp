#include "text/tone_marks.hpp"

#include <array>
#include <optional>
#include <utility>

#include "text/library.hpp"
#include "text/pinyin.hpp"
#include "text/utf8.hpp"

namespace fayin::text {
namespace {

constexpr char32_t kUmlautU = U'ü';

bool is_vowel(char32_t c) { return c == U'a' || c == U'e' || c == U'i' || c == U'o' || c == U'u' || c == kUmlautU || c == U'ê'; }

// The index of the vowel that carries the tone mark, or -1.
int mark_position(const std::u32string& s) {
  for (char32_t first : {U'a', U'e', U'ê'})
    if (const auto at = s.find(first); at != std::u32string::npos) return static_cast<int>(at);
  if (const auto at = s.find(U"ou"); at != std::u32string::npos) return static_cast<int>(at);
  for (int i = static_cast<int>(s.size()) - 1; i >= 0; --i)
    if (is_vowel(s[static_cast<std::size_t>(i)])) return i;
  return -1;
}

// Combining marks for ê, which has no precomposed tone-marked forms but ế and ề.
constexpr std::array<char32_t, 4> kCombiningTones = {U'\u0304', U'\u0301', U'\u030C', U'\u0300'};

}  // namespace

std::string tone_marked_pinyin(std::string_view numbered) {
  int tone = 5;
  if (!numbered.empty() && numbered.back() >= '0' && numbered.back() <= '5') {
    tone = numbered.back() == '0' ? 5 : numbered.back() - '0';
    numbered.remove_suffix(1);
  }
  const auto code_points = text::decode_utf8(numbered);
  if (!code_points) return std::string(numbered);
  std::u32string letters;
  for (const text::CodePoint& c : *code_points) letters.push_back(c.value == U'v' ? kUmlautU : c.value);
  const int at = tone == 5 ? -1 : mark_position(letters);
  std::string out;
  for (std::size_t i = 0; i < letters.size(); ++i) {
    const char32_t c = letters[i];
    if (static_cast<int>(i) != at) {
      text::append_utf8(c, out);
      continue;
    }
    if (const auto m = tone_marked_vowel(c, tone)) {
      text::append_utf8(*m, out);
      continue;
    }
    text::append_utf8(c, out);
    text::append_utf8(kCombiningTones[static_cast<std::size_t>(tone - 1)], out);
  }
  return out;
}

std::string tone_marked_text(std::string_view numbered) {
  std::string out;
  std::size_t at = 0;
  while (at < numbered.size()) {
    const std::size_t end = std::min(numbered.find(' ', at), numbered.size());
    if (end > at) {
      if (!out.empty()) out += ' ';
      out += tone_marked_pinyin(numbered.substr(at, end - at));
    }
    at = end + 1;
  }
  return out;
}

std::string readable_text(std::string_view numbered) {
  std::string marked = tone_marked_text(numbered);
  for (const CommonWord& w : common_words())
    if (w.text == marked) return std::string(w.hanzi) + " " + marked;
  return marked;
}

std::string typed_hanzi(std::string_view typed) {
  const auto code_points = text::decode_utf8(typed);
  if (!code_points) return std::string(typed);
  std::string out;
  bool gap = false;  // a blank or a pinyin syllable since the last character kept
  for (const text::CodePoint& c : *code_points) {
    if (is_pinyin_code_point(c.value) || is_field_blank(c.value) || c.value == U'\'' || c.value == U'’' || c.value == U':') {
      gap = true;
      continue;
    }
    if (gap && !out.empty()) out += ' ';
    gap = false;
    out += typed.substr(c.byte_offset, c.byte_length);
  }
  return out;
}

std::string readable_text(std::string_view numbered, std::string_view hanzi) {
  const std::string characters = typed_hanzi(hanzi);
  if (characters.empty()) return readable_text(numbered);
  return characters + " " + tone_marked_text(numbered);
}

}  // namespace fayin::text
