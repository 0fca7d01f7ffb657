#pragma once
// The text front end: UTF-8 text of pinyin, Hanzi or both ("zhī chī", "zhi1 chi1", "你好 ma5") to the
// syllables synthesis animates, each decomposed into initial + final phonemes.
//
// Tokens are separated by white space and common ASCII and CJK punctuation (， 。 ！ ？ 、 , . ! ? ; : / ...);
// apostrophes and hyphens separate syllables (xi'an, Xī-ān), and so does a tone number (ni3hao3).
// Toneless syllables are neutral (tone 5). Concatenated toneless syllables ("nihao") are not segmented:
// they are reported as not a syllable. A run of Hanzi gives one syllable per character, each read from
// the dictionary's words where a word matches (longest first) and otherwise by the character's own reading,
// with the tone sandhi of 一 and 不 (text/hanzi.hpp, docs/readings.md).
#include <expected>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "text/hanzi.hpp"
#include "text/syllable.hpp"
#include "text/text_error.hpp"

namespace fayin::text {

// The syllables of `utf8` in order (none for empty or all-punctuation text). The first problem is the
// error: invalid UTF-8 (by byte column), an unknown syllable, a character that is neither pinyin nor
// Hanzi, a Hanzi with no Mandarin reading, or any Hanzi when `hanzi` is nullptr.
std::expected<std::vector<Syllable>, TextError> parse_text(std::string_view utf8, const HanziDictionary* hanzi);

// As above, with the default dictionary (Unihan, terra_pinyin and CC-CEDICT: default_hanzi_dictionary), which is loaded once (on the first
// text that contains Hanzi) and kept; pinyin-only text never loads it.
std::expected<std::vector<Syllable>, TextError> parse_text(std::string_view utf8);

// The syllables' pinyin joined by single spaces: "ni3 hao3 ma5" (the input espeak-ng's
// cmn-latn-pinyin voice reads).
std::string to_tone_numbered(std::span<const Syllable> syllables);

}  // namespace fayin::text
