// npm pinyin's phrase dictionary as its lib/cjs/pinyin.js writes it (text/pinyin_phrases.hpp) on arbitrary bytes:
// parse_pinyin_phrases must answer with words or an error, and every word it returns must be two or more Hanzi with
// one syllable each: as many non-empty syllables, split at single spaces, as characters.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "text/hanzi.hpp"
#include "text/pinyin_phrases.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto words = fayin::text::parse_pinyin_phrases(text);
  if (!words) return 0;
  for (const auto& word : *words) {
    bool hanzi = word.hanzi.size() >= 2;
    for (const char32_t c : word.hanzi) hanzi = hanzi && fayin::text::is_hanzi(c);
    std::size_t syllables = 0;
    bool syllable_started = false;
    for (const char c : word.reading) {
      if (c != ' ') {
        if (!syllable_started) ++syllables;
        syllable_started = true;
      } else if (!syllable_started) {
        hanzi = false;  // an empty syllable: a leading, trailing or double space
      } else {
        syllable_started = false;
      }
    }
    hanzi = hanzi && syllable_started && syllables == word.hanzi.size();
    if (!hanzi) {
      std::fprintf(stderr, "phrases_fuzz: a word that is not two or more Hanzi with one syllable each\n");
      std::abort();
    }
  }
  return 0;
}
