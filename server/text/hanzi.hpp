#pragma once
// Hanzi to pinyin: each character's kMandarin readings from Unihan (Debian's unicode-data package,
// Unihan_Readings.txt.bz2, lines "U+77E5<TAB>kMandarin<TAB>zhī"), and a small table of common words whose
// characters are read differently from their first reading (银行 yín háng, 觉得 jué de).
#include <cstddef>
#include <expected>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::text {

inline constexpr std::string_view kUnihanReadingsPath = "/usr/share/unicode/Unihan_Readings.txt.bz2";

// True for the CJK ideograph blocks (URO, extensions A-H, compatibility ideographs) and 〇.
bool is_hanzi(char32_t c);

class HanziDictionary {
 public:
  struct Entry {
    char32_t code_point = 0;
    std::string readings;  // every kMandarin reading as Unihan writes it, space separated: "de dì"
  };

  // A word whose characters the table reads, one tone-numbered syllable per character.
  struct Word {
    std::u32string_view hanzi;  // U"银行"
    std::string_view pinyin;    // "yin2 hang2"
  };

  HanziDictionary() = default;
  // A dictionary of these entries (any order; a code point listed twice keeps its first entry).
  explicit HanziDictionary(std::vector<Entry> entries);

  // Reads every kMandarin line of a bzip2-compressed Unihan_Readings.txt (about 41,000 characters).
  // The error names the file and what failed: "unihan: /path: No such file or directory".
  static std::expected<HanziDictionary, std::string> load_unihan(const std::filesystem::path& path = kUnihanReadingsPath);

  // The first (most common) reading of a character as Unihan writes it ("zhī"), or nullopt.
  std::optional<std::string_view> reading(char32_t code_point) const;
  // All readings of a character, space separated ("de dì"), or nullopt.
  std::optional<std::string_view> readings(char32_t code_point) const;
  // All entries, sorted by code point.
  std::span<const Entry> entries() const { return entries_; }

  // The longest word of the word table that `text` begins with, or nullptr.
  static const Word* longest_word(std::u32string_view text);
  // The word table (about 35 entries).
  static std::span<const Word> words();

 private:
  const Entry* find(char32_t code_point) const;

  std::vector<Entry> entries_;  // sorted by code point, unique
};

// The dictionary at kUnihanReadingsPath, loaded on the first call only (thread-safe); later calls return
// the same dictionary or the same error.
std::expected<const HanziDictionary*, std::string> default_hanzi_dictionary();

}  // namespace fayin::text
