#pragma once
// Reading one pinyin syllable as written: tone marks (zhī), tone numbers (zhi1; 5 or 0 = neutral),
// ü written ü, v or u:, upper or lower case. A syllable without a tone mark or number is neutral
// (tone 5), as Unihan writes its neutral readings (的 de, 了 le).
//
// Tone marks are normalised to NFD by hand: the precomposed vowels āáǎà ēéěè īíǐì ōóǒò ūúǔù ǖǘǚǜ ü
// ê ếề (and ḿ ńňǹ, which only the interjections m and n carry), upper case too, become a base letter
// and a tone; the combining marks U+0304 U+0301 U+030C U+0300 after a vowel are tones 1-4, U+0308
// after u makes ü and U+0302 after e makes ê.
#include <cstddef>
#include <expected>
#include <optional>
#include <string>
#include <string_view>

#include "text/syllable.hpp"
#include "text/text_error.hpp"

namespace fayin::text {

struct SpelledSyllable {
  std::string letters;  // lower-case ASCII, v for ü, ê as itself: "zhi", "lv", "ê"
  int tone = 5;         // 1-4, 5 = neutral
};

// Removes the tone from one syllable token and normalises its spelling. Errors name the whole token
// at `column`: a tone mark together with a tone number, two tone marks, a tone mark on a consonant,
// a digit that is not last or not 0-5, or any code point that cannot be part of pinyin.
std::expected<SpelledSyllable, TextError> normalize_pinyin(std::string_view token, std::size_t column);

// One syllable token ("zhī", "zhi1", "lu:4", "Nǚ") as a Syllable: initial, final, tone, phonemes and
// the canonical tone-numbered pinyin ("zhi1", "lv4", "yue4", "ma5"). `column` is the token's 1-based
// code point column in the text it came from; Syllable::source is the token.
std::expected<Syllable, TextError> parse_pinyin_syllable(std::string_view token, std::size_t column);

// The precomposed lower-case vowel a e i o u ü with tone 1-4 (ā ... ǜ), or nullopt for another letter (ê too)
// or tone.
std::optional<char32_t> tone_marked_vowel(char32_t vowel, int tone);

// True for the code points a pinyin token is made of: ASCII letters and digits, the tone-marked and
// umlauted vowels above, and the combining marks. (':' belongs to a token only right after u.)
bool is_pinyin_code_point(char32_t c);

}  // namespace fayin::text
