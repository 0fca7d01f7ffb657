#include "text/finals.hpp"

#include <algorithm>
#include <array>

namespace fayin::text {
namespace {

constexpr std::array<std::string_view, 21> kInitials = {
    "b", "p", "m", "f", "d", "t", "n", "l", "g", "k", "h",
    "j", "q", "x", "zh", "ch", "sh", "r", "z", "c", "s"};

// name, phonemes, spelled after an initial, spelled alone. Phonemes are the third column of
// ../shared/reference/mandarin_finals.tsv; the apical vowels are spelled "i" after their initials, which
// decompose() handles before this table is consulted.
constexpr std::array<Final, 39> kFinals = {{
    {"a", "a", "a", "a"},
    {"o", "o", "o", "o"},
    {"e", "e", "e", "e"},
    {"ê", "E", "", "eh"},
    {"i", "i", "i", "yi"},
    {"u", "u", "u", "wu"},
    {"ü", "v", "v", "yu"},
    {"-i[ɿ]", "ii", "", ""},
    {"-i[ʅ]", "iii", "", ""},
    {"er", "er", "", "er"},
    {"ai", "a i", "ai", "ai"},
    {"ei", "e i", "ei", "ei"},
    {"ao", "A u", "ao", "ao"},
    {"ou", "o u", "ou", "ou"},
    {"ia", "i a", "ia", "ya"},
    {"ie", "i E", "ie", "ye"},
    {"ua", "u a", "ua", "wa"},
    {"uo", "u o", "uo", "wo"},
    {"üe", "v E", "ve", "yue"},
    {"iao", "i A u", "iao", "yao"},
    {"iou", "i o u", "iu", "you"},
    {"uai", "u a i", "uai", "wai"},
    {"uei", "u e i", "ui", "wei"},
    {"an", "a n", "an", "an"},
    {"ian", "i E n", "ian", "yan"},
    {"uan", "u a n", "uan", "wan"},
    {"üan", "v E n", "van", "yuan"},
    {"en", "@ n", "en", "en"},
    {"in", "i n", "in", "yin"},
    {"uen", "u @ n", "un", "wen"},
    {"ün", "v n", "vn", "yun"},
    {"ang", "A ng", "ang", "ang"},
    {"iang", "i A ng", "iang", "yang"},
    {"uang", "u A ng", "uang", "wang"},
    {"eng", "e ng", "eng", "eng"},
    {"ing", "i ng", "ing", "ying"},
    {"ueng", "u e ng", "", "weng"},
    {"ong", "u ng", "ong", ""},  // never written without an initial; alone it stays "ong"
    {"iong", "i u ng", "iong", "yong"},
}};

constexpr std::string_view kNotASyllable = "not a Mandarin syllable";

// Interjections that are a bare nasal: there is no vowel to animate and no final to decompose into.
constexpr std::array<std::string_view, 5> kNasalInterjections = {"m", "n", "hm", "ng", "hng"};

bool contains(std::span<const std::string_view> set, std::string_view s) {
  return std::ranges::find(set, s) != set.end();
}

bool is_jqx(std::string_view initial) { return initial == "j" || initial == "q" || initial == "x"; }

bool is_dental_sibilant(std::string_view initial) {
  return initial == "z" || initial == "c" || initial == "s";
}

bool is_retroflex(std::string_view initial) {
  return initial == "zh" || initial == "ch" || initial == "sh" || initial == "r";
}

bool is_labial(std::string_view initial) {
  return initial == "b" || initial == "p" || initial == "m" || initial == "f";
}

// Finals by their medial: the apical vowels start with "-" and belong to neither series.
bool has_i_medial(const Final& f) { return f.name.starts_with('i'); }
bool has_u_umlaut_medial(const Final& f) { return f.name.starts_with("ü"); }

std::string ascii_name(const Final& f) {
  std::string out(f.name);
  const std::string_view umlaut = "ü";
  if (const auto at = out.find(umlaut); at != std::string::npos) out.replace(at, umlaut.size(), "v");
  return out;
}

std::string_view longest_initial(std::string_view letters) {
  for (std::string_view two : {"zh", "ch", "sh"}) {
    if (letters.starts_with(two)) return two;
  }
  for (std::string_view one : kInitials) {
    if (letters.starts_with(one)) return one;
  }
  return {};
}

// Written form after the initial: ü is u after j q x, v after n l.
std::string spell_after(std::string_view initial, const Final& f) {
  std::string spelled(f.spelled);
  if (is_jqx(initial) && spelled.starts_with('v')) spelled[0] = 'u';
  return std::string(initial) + spelled;
}

// Which finals an initial takes, by the broad gaps of the Mandarin syllable table (Duanmu 2007,
// table 2.4); checked against every kMandarin reading in Unihan by the tests.
std::expected<void, std::string> check_combination(std::string_view initial, const Final& f) {
  const auto refuse = [&] {
    return std::unexpected(std::string(kNotASyllable) + ": " + std::string(initial) +
                           " does not take the final " + std::string(f.name));
  };
  if (is_jqx(initial) && !has_i_medial(f) && !has_u_umlaut_medial(f)) return refuse();
  if (has_u_umlaut_medial(f)) {
    const bool lateral_or_nasal = (initial == "n" || initial == "l") && (f.name == "ü" || f.name == "üe");
    if (!is_jqx(initial) && !lateral_or_nasal) return refuse();
  }
  if (has_i_medial(f) && (is_dental_sibilant(initial) || is_retroflex(initial) || initial == "g" ||
                          initial == "k" || initial == "h")) {
    return refuse();
  }
  if (f.name == "o" && !is_labial(initial) && initial != "l") return refuse();  // lo: 囖
  if (f.name == "uo" && is_labial(initial)) return refuse();                    // written bo, po, mo, fo
  return {};
}

std::expected<Decomposition, std::string> decompose_zero_initial(std::string_view letters) {
  std::string rest(letters);
  if (rest.starts_with("yv")) rest[1] = 'u';  // yü is yu
  for (const Final& f : kFinals) {
    if (!f.standalone.empty() && f.standalone == rest) return Decomposition{{}, &f, std::string(f.standalone)};
  }
  // A final named alone, as in a drill of vowels ("a o e i u", "u/ü").
  for (const Final& f : kFinals) {
    if (f.name.starts_with('-') || ascii_name(f) != rest) continue;
    return Decomposition{{}, &f, f.standalone.empty() ? rest : std::string(f.standalone)};
  }
  return std::unexpected(std::string(kNotASyllable));
}

std::expected<Decomposition, std::string> decompose_with_initial(std::string_view initial,
                                                                 std::string_view after) {
  std::string rest(after);
  if (rest.empty()) return std::unexpected(std::string(kNotASyllable));
  if (is_jqx(initial) && rest.starts_with('u')) rest[0] = 'v';
  if ((initial == "n" || initial == "l") && rest == "ue") rest = "ve";  // the older spelling lue, nue
  if (rest == "i" && is_dental_sibilant(initial)) {
    return Decomposition{initial, find_final("-i[ɿ]"), std::string(initial) + "i"};
  }
  if (rest == "i" && is_retroflex(initial)) {
    return Decomposition{initial, find_final("-i[ʅ]"), std::string(initial) + "i"};
  }
  const auto found = std::ranges::find(kFinals, std::string_view(rest), &Final::spelled);
  if (found == kFinals.end()) return std::unexpected(std::string(kNotASyllable));
  if (auto ok = check_combination(initial, *found); !ok) return std::unexpected(ok.error());
  return Decomposition{initial, &*found, spell_after(initial, *found)};
}

}  // namespace

std::span<const std::string_view> initials() { return kInitials; }

std::span<const Final> finals() { return kFinals; }

const Final* find_final(std::string_view name) {
  const auto found = std::ranges::find(kFinals, name, &Final::name);
  return found == kFinals.end() ? nullptr : &*found;
}

std::expected<Decomposition, std::string> decompose(std::string_view letters) {
  if (letters.empty()) return std::unexpected(std::string(kNotASyllable));
  if (contains(kNasalInterjections, letters)) {
    return std::unexpected("interjection without a final; not animated");
  }
  if (letters == "yo") {
    return std::unexpected("interjection with the final io, which is not one of the 39; not animated");
  }
  // Unihan spells one character (U+259B7) wòng; it is the zero-initial form of ueng, written weng.
  if (letters == "wong") return Decomposition{{}, find_final("ueng"), "weng"};
  const std::string_view initial = longest_initial(letters);
  if (initial.empty()) return decompose_zero_initial(letters);
  return decompose_with_initial(initial, letters.substr(initial.size()));
}

}  // namespace fayin::text
