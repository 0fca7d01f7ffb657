#include "text/phoneme.hpp"

#include <array>

namespace fayin::text {
namespace {

using enum Manner;

constexpr std::array<Phoneme, 34> kInventory = {{
    // the 21 initials
    {"b", "p", stop, false},
    {"p", "pʰ", stop, true},
    {"m", "m", nasal, false},
    {"f", "f", fricative, false},
    {"d", "t", stop, false},
    {"t", "tʰ", stop, true},
    {"n", "n", nasal, false},
    {"l", "l", lateral, false},
    {"g", "k", stop, false},
    {"k", "kʰ", stop, true},
    {"h", "x", fricative, false},
    {"j", "tɕ", affricate, false},
    {"q", "tɕʰ", affricate, true},
    {"x", "ɕ", fricative, false},
    {"zh", "ʈʂ", affricate, false},
    {"ch", "ʈʂʰ", affricate, true},
    {"sh", "ʂ", fricative, false},
    {"r", "ʐ", approximant, false},
    {"z", "ts", affricate, false},
    {"c", "tsʰ", affricate, true},
    {"s", "s", fricative, false},
    // vowels of the finals (medial i u ü are the vowels i u v as glides)
    {"a", "a", vowel, false},
    {"A", "ɑ", vowel, false},
    {"E", "ɛ", vowel, false},
    {"o", "o", vowel, false},
    {"e", "ɤ", vowel, false},
    {"@", "ə", vowel, false},
    {"i", "i", vowel, false},
    {"u", "u", vowel, false},
    {"v", "y", vowel, false},
    {"ii", "ɹ̩", vowel, false},
    {"iii", "ɻ̩", vowel, false},
    {"er", "ɚ", vowel, false},
    // the velar nasal coda (the alveolar coda is the initial n)
    {"ng", "ŋ", nasal, false},
}};

}  // namespace

std::span<const Phoneme> phoneme_inventory() { return kInventory; }

const Phoneme* find_phoneme(std::string_view id) {
  for (const Phoneme& p : kInventory) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

std::string_view to_string(Manner m) {
  switch (m) {
    case Manner::stop: return "stop";
    case Manner::affricate: return "affricate";
    case Manner::fricative: return "fricative";
    case Manner::nasal: return "nasal";
    case Manner::lateral: return "lateral";
    case Manner::approximant: return "approximant";
    case Manner::vowel: return "vowel";
  }
  return "vowel";
}

bool is_vowel(std::string_view id) {
  const Phoneme* p = find_phoneme(id);
  return p != nullptr && p->manner == Manner::vowel;
}

bool is_high_vowel(std::string_view id) { return id == "i" || id == "u" || id == "v"; }

}  // namespace fayin::text
