#pragma once
// The Mandarin phoneme inventory fayin animates: the segments that the 21 initials and the 39 finals
// (the paper's 36 plus the two apical vowels -i [ɿ], -i [ʅ] and ê) decompose into.
// Ids follow ../shared/reference/mandarin_finals.tsv: consonants by their pinyin letter, vowels
// a A(ɑ) E(ɛ) o e(ɤ) @(ə) i u v(y) ii(ɿ) iii(ʅ) er, and the codas n, ng.
#include <span>
#include <string_view>

namespace fayin::text {

enum class Manner { stop, affricate, fricative, nasal, lateral, approximant, vowel };

struct Phoneme {
  std::string_view id;   // database id, e.g. "zh", "ii", "A"
  std::string_view ipa;  // broad IPA, e.g. "ʈʂ"
  Manner manner;
  bool aspirated;  // p t k c ch q
};

// All phonemes, consonants first, in a fixed order (the database seeds in this order).
std::span<const Phoneme> phoneme_inventory();

// The phoneme with this id, or nullptr.
const Phoneme* find_phoneme(std::string_view id);

// The manner's name as the store and the API spell it: "stop", "affricate", ... "vowel".
std::string_view to_string(Manner m);

// Whether the id names a vowel of the inventory.
bool is_vowel(std::string_view id);
// i u v (ü): the vowels that also serve as medial glides and off-glides.
bool is_high_vowel(std::string_view id);

}  // namespace fayin::text
