// The text front end (text/front_end.hpp) on arbitrary bytes as UTF-8: pinyin with tone marks or numbers, Hanzi
// read through the Unihan dictionary (loaded once), punctuation; then the single-syllable readers on the whole
// input as one token, as the routes call them for a text field.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "text/front_end.hpp"
#include "text/pinyin.hpp"
#include "text/utf8.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (auto syllables = fayin::text::parse_text(text)) {
    const std::string spoken = fayin::text::to_tone_numbered(*syllables);
    // What parse_text made must parse again to the same syllables: espeak-ng is fed exactly this text.
    auto again = fayin::text::parse_text(spoken, nullptr);
    if (!again || fayin::text::to_tone_numbered(*again) != spoken) {
      std::fprintf(stderr, "text_fuzz: tone-numbered '%s' does not parse back to itself\n", spoken.c_str());
      std::abort();
    }
  }
  if (auto code_points = fayin::text::decode_utf8(text)) {
    std::string out;
    for (const auto& c : *code_points) fayin::text::append_utf8(c.value, out);
    if (out != text) {
      std::fprintf(stderr, "text_fuzz: decode_utf8 + append_utf8 does not give the input back\n");
      std::abort();
    }
  }
  if (size <= 64) {
    (void)fayin::text::normalize_pinyin(text, 1);
    (void)fayin::text::parse_pinyin_syllable(text, 1);
  }
  return 0;
}
