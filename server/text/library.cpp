#include "text/library.hpp"

#include <array>

namespace fayin::text {
namespace {

// Table 2, in the paper's column order.
constexpr std::array kPairs = {
    ConfusablePair{"u-v", "u", "ü", "rounded back vs rounded front vowel", 0.90},
    ConfusablePair{"a-o", "a", "o", "open vowel vs rounded mid vowel", 1.00},
    ConfusablePair{"e-i", "e", "i", "mid unrounded vs close front vowel", 0.90},
    ConfusablePair{"ge-de", "gē", "dē", "velar vs alveolar stop", 0.85},
    ConfusablePair{"le-ne", "lē", "nē", "lateral vs nasal", 0.80},
    ConfusablePair{"xi-qi", "xī", "qī", "fricative vs aspirated affricate", 0.80},
    ConfusablePair{"ri-chi", "rī", "chī", "retroflex approximant vs aspirated affricate", 0.85},
    ConfusablePair{"zi-zhi", "zī", "zhī", "flat vs retroflex affricate", 1.00},
    ConfusablePair{"ci-chi", "cī", "chī", "flat vs retroflex aspirated affricate", 1.00},
    ConfusablePair{"si-shi", "sī", "shī", "flat vs retroflex fricative", 0.90},
};

// Table 3's texts (which include Table 1's), grouped as §2 names them. Table 3 prints "u" twice; the second,
// in the initials' column, is read as ü, the pair u/ü of Table 2.
constexpr std::array<std::string_view, 6> kFinals = {"a", "o", "e", "i", "u", "ü"};
constexpr std::array<std::string_view, 7> kInitials = {"gē", "dē", "lē", "nē", "qī", "xī", "hē"};
constexpr std::array<std::string_view, 7> kRetroflex = {"zī", "cī", "sī", "rī", "zhī", "chī", "shī"};

constexpr std::array kGroups = {
    TextGroup{"finals", "Finals", "韵母", kFinals},
    TextGroup{"initials", "Initials", "声母", kInitials},
    TextGroup{"retroflex", "Retroflex and flat initials", "卷舌音", kRetroflex},
};

}  // namespace

std::span<const ConfusablePair> confusable_pairs() { return kPairs; }
std::span<const TextGroup> fallible_text_groups() { return kGroups; }

}  // namespace fayin::text
