#pragma once
// The phrase dictionary of the npm package pinyin 4.0.0 (hotoo/pinyin, MIT): 41,140 words with one reading each, tone
// marked, bundled in the package's lib/cjs/pinyin.js as one object literal, a member a line:
//   const phrases_dict = {
//       "便宜": [["pián"], ["yí"]],
//       "朝阳": [["zhāo","cháo"], ["yáng"]],
//   };
// fayin reads it as its third word list (docs/readings.md); the package is installed from data/pinyin's lock file.
#include <expected>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::text {

struct PinyinPhrase {
  std::u32string hanzi;  // U"便宜": two or more Hanzi, nothing else
  std::string reading;   // as written, a syllable a character, space separated: "pián yí"
};

// The words of two or more Hanzi in `text`, in the file's order, each with one syllable a character. A word with another
// character (阿Ｑ) is skipped, and so is one that gives a syllable two readings (朝阳 zhāo or cháo yáng: it gives the word
// no one reading) or that has more or fewer syllables than characters (pinyin 4.0.0 has none). The error says where the
// object stops being such a literal: "line 41300: expected '\"'"; a word without syllables (`[]`) and a syllable that
// is empty or holds a space are errors.
std::expected<std::vector<PinyinPhrase>, std::string> parse_pinyin_phrases(std::string_view text);

// parse_pinyin_phrases of a file; the error names it: "phrases: /path: No such file or directory".
std::expected<std::vector<PinyinPhrase>, std::string> read_pinyin_phrases(const std::filesystem::path& path);

}  // namespace fayin::text
