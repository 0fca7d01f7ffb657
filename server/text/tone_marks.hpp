#pragma once
// Tone-numbered pinyin, as the store keeps it ("zhi1 dao4"), written as a person reads it: with tone marks, and
// with the Hanzi of a common word of the library (text/library.hpp) when the text is one ("老师 lǎo shī").
// Machine formats (JSON, the CSVs' text columns) keep the numbers; pages, reports, contact sheets and the CSVs'
// `_read` columns show these.
#include <string>
#include <string_view>

namespace fayin::text {

// One syllable as fayin normalizes it (text::Syllable::pinyin: "zhi1", "lv4", "ma5") with its tone mark where
// pinyin puts it (on a or e, else on the o of ou, else on the last vowel) and v written ü: "zhī", "lǜ", "ma",
// "xiū", "guì". Text without a tone digit is tone 5 (no mark).
std::string tone_marked_pinyin(std::string_view numbered);

// Every space-separated syllable of a stored text tone-marked: "zhi1 dao4" → "zhī dào".
std::string tone_marked_text(std::string_view numbered);

// tone_marked_text, after the Hanzi of the library's common word whose pinyin it is: "lao3 shi1" → "老师 lǎo
// shī"; "zhi1" → "zhī".
std::string readable_text(std::string_view numbered);

// The characters of a text as typed, without the pinyin typed among them (docs/records.md, "Texts typed in Hanzi"):
// each run of pinyin (letters, digits, tone marks, ' and :) and white space between two characters becomes one
// space, and is dropped at either end: "你好 ma5" → "你好", "我 ai4 你" → "我 你", "知道" → "知道"; "" for pinyin.
std::string typed_hanzi(std::string_view typed);

// tone_marked_text after the characters of the text as it was typed when that had Hanzi (typed_hanzi; records keep
// the text as typed beside the numbers): "zhi1 dao4" typed as 知道 → "知道 zhī dào", "ni3 hao3 ma5" typed as 你好 ma5
// → "你好 nǐ hǎo ma" (the whole reading once, the typed pinyin not twice); without it (hanzi ""),
// readable_text(numbered).
std::string readable_text(std::string_view numbered, std::string_view hanzi);

}  // namespace fayin::text
