#include "text/front_end.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "text/pinyin.hpp"
#include "text/tone_sandhi.hpp"
#include "text/utf8.hpp"

namespace fayin::text {
namespace {

// Code points that end a token. Apostrophes and hyphens are here too: between pinyin syllables they
// only mark the boundary (xi'an). ':' is a separator except right after u, where it spells ü.
constexpr std::u32string_view kSeparators =
    U" \t\n\r\v\f\u00A0\u3000"
    U",.!?;:()[]\"'-~/"
    U"，。！？、；：“”‘’（）《》〈〉「」『』【】…—～·\u2010";

constexpr std::string_view kNotPinyinOrHanzi = "not pinyin or a Chinese character";
constexpr std::string_view kNoDictionary = "a Chinese character needs the Unihan dictionary, which is not loaded";

using CodePoints = std::vector<CodePoint>;

bool is_separator(char32_t c) { return kSeparators.find(c) != std::u32string_view::npos; }

bool is_ascii_u(char32_t c) { return c == U'u' || c == U'U'; }

bool is_ascii_digit(char32_t c) { return c >= U'0' && c <= U'9'; }

// One past the last code point of the pinyin syllable token starting at `begin`; a tone number ends it.
std::size_t pinyin_token_end(const CodePoints& cps, std::size_t begin) {
  std::size_t k = begin;
  while (k < cps.size()) {
    const char32_t c = cps[k].value;
    const bool umlaut_colon = c == U':' && k > begin && is_ascii_u(cps[k - 1].value);
    if (!is_pinyin_code_point(c) && !umlaut_colon) break;
    ++k;
    if (is_ascii_digit(c)) break;
  }
  return k;
}

std::size_t hanzi_run_end(const CodePoints& cps, std::size_t begin) {
  std::size_t k = begin;
  while (k < cps.size() && is_hanzi(cps[k].value)) ++k;
  return k;
}

// The bytes of code points [begin, end).
std::string_view slice(std::string_view utf8, const CodePoints& cps, std::size_t begin, std::size_t end) {
  const std::size_t from = cps[begin].byte_offset;
  const std::size_t to = end < cps.size() ? cps[end].byte_offset : utf8.size();
  return utf8.substr(from, to - from);
}

TextError invalid_utf8(std::string_view utf8, std::size_t byte_offset) {
  char hex[5];
  std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(utf8[byte_offset]));
  return {hex, byte_offset + 1, "invalid UTF-8 (the column counts bytes)"};
}

// Reads one tone-numbered or Unihan reading as the syllable of the character `hanzi` at `column`.
std::expected<Syllable, TextError> read_character(std::string_view reading, const std::string& hanzi, std::size_t column) {
  auto syllable = parse_pinyin_syllable(reading, column);
  if (!syllable) { return std::unexpected(TextError{hanzi, column, "read \"" + std::string(reading) + "\": " + syllable.error().message}); }
  syllable->source = hanzi;
  return syllable;
}

// The numerals a measure word follows.
constexpr std::u32string_view kNumerals = U"一二两三四五六七八九十百千万几半";

// The reading of a character outside dictionary words that the character before it decides, or nullopt: 只 after a
// numeral is the measure word zhī (一只鸟, 两只手), one of the two readings the standard lists for it; alone it is
// zhǐ, "only" (只是, 只要 and 只得 are dictionary words).
std::optional<std::string_view> reading_after(char32_t character, char32_t before) {
  if (character == U'只' && kNumerals.find(before) != std::u32string_view::npos) return "zhi1";
  return std::nullopt;
}

// Appends the syllables of the Hanzi run [begin, end): dictionary words, longest first, else each character's
// own reading (or reading_after's), with the tone sandhi of 一 and 不 read as characters (a dictionary word carries its own: 一个 yí gè).
std::expected<void, TextError> read_hanzi_run(const CodePoints& cps, std::size_t begin, std::size_t end, const HanziDictionary& hanzi,
                                              std::vector<Syllable>& out) {
  std::u32string run;
  for (std::size_t k = begin; k < end; ++k) run.push_back(cps[k].value);
  const std::size_t first = out.size();
  std::vector<bool> in_word;
  std::size_t k = begin;
  while (k < end) {
    if (const auto* word = hanzi.longest_word(std::u32string_view(run).substr(k - begin))) {
      std::string_view rest = word->pinyin;
      for (const char32_t character : word->hanzi) {
        const auto space = rest.find(' ');
        auto syllable = read_character(rest.substr(0, space), to_utf8(character), k + 1);
        if (!syllable) return std::unexpected(syllable.error());
        out.push_back(std::move(*syllable));
        in_word.push_back(true);
        rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
        ++k;
      }
      continue;
    }
    const std::string character = to_utf8(cps[k].value);
    const auto after = k == begin ? std::nullopt : reading_after(cps[k].value, cps[k - 1].value);
    const auto reading = after ? after : hanzi.reading(cps[k].value);
    if (!reading) return std::unexpected(TextError{character, k + 1, "no Mandarin reading in Unihan"});
    auto syllable = read_character(*reading, character, k + 1);
    if (!syllable) return std::unexpected(syllable.error());
    out.push_back(std::move(*syllable));
    in_word.push_back(false);
    ++k;
  }
  for (std::size_t i = 0; i + 1 < in_word.size(); ++i) {
    if (in_word[i]) continue;
    const char32_t before = i == 0 ? U'\0' : run[i - 1];
    if (const auto tone = yi_bu_sandhi(run[i], before, out[first + i + 1].tone)) {
      auto syllable = read_character(*tone, out[first + i].source, out[first + i].column);
      if (!syllable) return std::unexpected(syllable.error());
      out[first + i] = std::move(*syllable);
    }
  }
  return {};
}

}  // namespace

std::expected<std::vector<Syllable>, TextError> parse_text(std::string_view utf8, const HanziDictionary* hanzi) {
  const auto decoded = decode_utf8(utf8);
  if (!decoded) return std::unexpected(invalid_utf8(utf8, decoded.error()));
  const CodePoints& cps = *decoded;

  std::vector<Syllable> out;
  std::size_t k = 0;
  while (k < cps.size()) {
    const char32_t c = cps[k].value;
    if (is_pinyin_code_point(c)) {
      const std::size_t end = pinyin_token_end(cps, k);
      auto syllable = parse_pinyin_syllable(slice(utf8, cps, k, end), k + 1);
      if (!syllable) return std::unexpected(syllable.error());
      out.push_back(std::move(*syllable));
      k = end;
      continue;
    }
    if (is_separator(c)) {
      ++k;
      continue;
    }
    if (!is_hanzi(c)) return std::unexpected(TextError{to_utf8(c), k + 1, std::string(kNotPinyinOrHanzi)});
    if (hanzi == nullptr) return std::unexpected(TextError{to_utf8(c), k + 1, std::string(kNoDictionary)});
    const std::size_t end = hanzi_run_end(cps, k);
    if (auto ok = read_hanzi_run(cps, k, end, *hanzi, out); !ok) return std::unexpected(ok.error());
    k = end;
  }
  return out;
}

std::expected<std::vector<Syllable>, TextError> parse_text(std::string_view utf8) {
  const auto decoded = decode_utf8(utf8);
  if (!decoded) return parse_text(utf8, nullptr);
  const auto first_hanzi = std::ranges::find_if(*decoded, is_hanzi, &CodePoint::value);
  if (first_hanzi == decoded->end()) return parse_text(utf8, nullptr);
  const auto dictionary = default_hanzi_dictionary();
  if (!dictionary) {
    const auto column = static_cast<std::size_t>(first_hanzi - decoded->begin()) + 1;
    return std::unexpected(TextError{to_utf8(first_hanzi->value), column, "cannot read Chinese characters: " + dictionary.error()});
  }
  return parse_text(utf8, *dictionary);
}

std::string to_tone_numbered(std::span<const Syllable> syllables) {
  std::string out;
  for (const Syllable& s : syllables) {
    if (!out.empty()) out.push_back(' ');
    out += s.pinyin;
  }
  return out;
}

}  // namespace fayin::text
