#include "text/finals.hpp"

#include <algorithm>
#include <array>

namespace fayin::text {
namespace {

constexpr std::array<std::string_view, 21> kInitials = {"b", "p", "m", "f",  "d",  "t",  "n", "l", "g", "k", "h",
                                                        "j", "q", "x", "zh", "ch", "sh", "r", "z", "c", "s"};

// name, phonemes, spelled after an initial, spelled alone, the initials it takes. Phonemes are the
// third column of ../shared/reference/mandarin_finals.tsv. The initials are the Mandarin syllables
// that Unihan's kMandarin readings attest (rare ones included: fiao 覅, biang, lo 囖, cei, kei), plus the
// standard dia (嗲), dei (得 děi) and zhei (这 zhèi), which Unihan does not list. The apical vowels are spelled "i" after their initials,
// which decompose() handles before this table is consulted.
constexpr std::array<Final, 39> kFinals = {{
    {"a", "a", "a", "a", "b p m f d t n l g k h zh ch sh z c s"},
    {"o", "o", "o", "o", "b p m f l"},
    {"e", "e", "e", "e", "m d t n l g k h zh ch sh r z c s"},
    {"ê", "E", "", "eh", ""},
    {"i", "i", "i", "yi", "b p m d t n l j q x"},
    {"u", "u", "u", "wu", "b p m f d t n l g k h zh ch sh r z c s"},
    {"ü", "v", "v", "yu", "n l j q x"},
    {"-i[ɿ]", "ii", "", "", "z c s"},
    {"-i[ʅ]", "iii", "", "", "zh ch sh r"},
    {"er", "er", "", "er", ""},
    {"ai", "a i", "ai", "ai", "b p m d t n l g k h zh ch sh z c s"},
    {"ei", "e i", "ei", "ei", "b p m f d n l g k h zh sh z c"},
    {"ao", "A u", "ao", "ao", "b p m d t n l g k h zh ch sh r z c s"},
    {"ou", "o u", "ou", "ou", "p m f d t n l g k h zh ch sh r z c s"},
    {"ia", "i a", "ia", "ya", "d l j q x"},
    {"ie", "i E", "ie", "ye", "b p m d t n l j q x"},
    {"ua", "u a", "ua", "wa", "g k h zh ch sh r"},
    {"uo", "u o", "uo", "wo", "d t n l g k h zh ch sh r z c s"},
    {"üe", "v E", "ve", "yue", "n l j q x"},
    {"iao", "i A u", "iao", "yao", "b p m f d t n l j q x"},
    {"iou", "i o u", "iu", "you", "m d n l j q x"},
    {"uai", "u a i", "uai", "wai", "g k h zh ch sh"},
    {"uei", "u e i", "ui", "wei", "d t g k h zh ch sh r z c s"},
    {"an", "a n", "an", "an", "b p m f d t n l g k h zh ch sh r z c s"},
    {"ian", "i E n", "ian", "yan", "b p m d t n l j q x"},
    {"uan", "u a n", "uan", "wan", "d t n l g k h zh ch sh r z c s"},
    {"üan", "v E n", "van", "yuan", "j q x"},
    {"en", "@ n", "en", "en", "b p m f d n g k h zh ch sh r z c s"},
    {"in", "i n", "in", "yin", "b p m d n l j q x"},
    {"uen", "u @ n", "un", "wen", "d t n l g k h zh ch sh r z c s"},
    {"ün", "v n", "vn", "yun", "j q x"},
    {"ang", "A ng", "ang", "ang", "b p m f d t n l g k h zh ch sh r z c s"},
    {"iang", "i A ng", "iang", "yang", "b n l j q x"},
    {"uang", "u A ng", "uang", "wang", "g k h zh ch sh"},
    {"eng", "e ng", "eng", "eng", "b p m f d t n l g k h zh ch sh r z c s"},
    {"ing", "i ng", "ing", "ying", "b p m d t n l j q x"},
    {"ueng", "u e ng", "", "weng", ""},
    {"ong", "u ng", "ong", "", "d t n l g k h zh ch r z c s"},  // alone, it stays "ong"
    {"iong", "i u ng", "iong", "yong", "j q x"},
}};

constexpr std::string_view kNotASyllable = "not a Mandarin syllable";

// Interjections that are a bare nasal: there is no vowel to animate and no final to decompose into.
constexpr std::array<std::string_view, 5> kNasalInterjections = {"m", "n", "hm", "ng", "hng"};

bool contains(std::span<const std::string_view> set, std::string_view s) { return std::ranges::find(set, s) != set.end(); }

bool is_jqx(std::string_view initial) { return initial == "j" || initial == "q" || initial == "x"; }

bool is_dental_sibilant(std::string_view initial) { return initial == "z" || initial == "c" || initial == "s"; }

bool is_retroflex(std::string_view initial) { return initial == "zh" || initial == "ch" || initial == "sh" || initial == "r"; }

// The name with v for ü ("üan" -> "van"), as the letters of a normalized syllable spell it.
std::string ascii_name(const Final& f) {
  constexpr std::string_view kUmlaut = "ü";
  std::string out;
  for (std::string_view rest = f.name; !rest.empty();) {
    const bool umlaut = rest.starts_with(kUmlaut);
    out.push_back(umlaut ? 'v' : rest.front());
    rest.remove_prefix(umlaut ? kUmlaut.size() : 1);
  }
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

// Whether the final follows this initial in some Mandarin syllable (Final::initials).
bool takes_initial(const Final& f, std::string_view initial) {
  for (std::string_view rest = f.initials; !rest.empty();) {
    const auto space = rest.find(' ');
    if (rest.substr(0, space) == initial) return true;
    rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
  }
  return false;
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

std::expected<Decomposition, std::string> decompose_with_initial(std::string_view initial, std::string_view after) {
  std::string rest(after);
  if (rest.empty()) return std::unexpected(std::string(kNotASyllable));
  if (is_jqx(initial) && rest.starts_with('u')) rest[0] = 'v';
  if ((initial == "n" || initial == "l") && rest == "ue") rest = "ve";  // the older spelling lue, nue
  if (rest == "i" && is_dental_sibilant(initial)) { return Decomposition{initial, find_final("-i[ɿ]"), std::string(initial) + "i"}; }
  if (rest == "i" && is_retroflex(initial)) { return Decomposition{initial, find_final("-i[ʅ]"), std::string(initial) + "i"}; }
  const auto found = std::ranges::find(kFinals, std::string_view(rest), &Final::spelled);
  if (found == kFinals.end()) return std::unexpected(std::string(kNotASyllable));
  if (!takes_initial(*found, initial)) {
    return std::unexpected(std::string(kNotASyllable) + ": " + std::string(initial) + " does not take the final " +
                           std::string(found->name));
  }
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
  if (contains(kNasalInterjections, letters)) { return std::unexpected("interjection without a final; not animated"); }
  if (letters == "yo") { return std::unexpected("interjection with the final io, which is not one of the 39; not animated"); }
  // Unihan spells one character (U+259B7) wòng; it is the zero-initial form of ueng, written weng.
  if (letters == "wong") return Decomposition{{}, find_final("ueng"), "weng"};
  const std::string_view initial = longest_initial(letters);
  if (initial.empty()) return decompose_zero_initial(letters);
  return decompose_with_initial(initial, letters.substr(initial.size()));
}

}  // namespace fayin::text
