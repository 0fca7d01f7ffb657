#include "text/pinyin.hpp"

#include <algorithm>
#include <array>

#include "text/finals.hpp"
#include "text/utf8.hpp"

namespace fayin::text {
namespace {

struct Precomposed {
  char32_t composed;
  char32_t base;  // lower case
  int tone;       // 0 = no tone mark (ü, ê)
};

constexpr std::array<Precomposed, 64> kPrecomposed = {{
    {U'ā', U'a', 1}, {U'á', U'a', 2}, {U'ǎ', U'a', 3}, {U'à', U'a', 4}, {U'ē', U'e', 1}, {U'é', U'e', 2}, {U'ě', U'e', 3}, {U'è', U'e', 4},
    {U'ī', U'i', 1}, {U'í', U'i', 2}, {U'ǐ', U'i', 3}, {U'ì', U'i', 4}, {U'ō', U'o', 1}, {U'ó', U'o', 2}, {U'ǒ', U'o', 3}, {U'ò', U'o', 4},
    {U'ū', U'u', 1}, {U'ú', U'u', 2}, {U'ǔ', U'u', 3}, {U'ù', U'u', 4}, {U'ǖ', U'ü', 1}, {U'ǘ', U'ü', 2}, {U'ǚ', U'ü', 3}, {U'ǜ', U'ü', 4},
    {U'ü', U'ü', 0}, {U'ê', U'ê', 0}, {U'ế', U'ê', 2}, {U'ề', U'ê', 4}, {U'ḿ', U'm', 2}, {U'ń', U'n', 2}, {U'ň', U'n', 3}, {U'ǹ', U'n', 4},
    {U'Ā', U'a', 1}, {U'Á', U'a', 2}, {U'Ǎ', U'a', 3}, {U'À', U'a', 4}, {U'Ē', U'e', 1}, {U'É', U'e', 2}, {U'Ě', U'e', 3}, {U'È', U'e', 4},
    {U'Ī', U'i', 1}, {U'Í', U'i', 2}, {U'Ǐ', U'i', 3}, {U'Ì', U'i', 4}, {U'Ō', U'o', 1}, {U'Ó', U'o', 2}, {U'Ǒ', U'o', 3}, {U'Ò', U'o', 4},
    {U'Ū', U'u', 1}, {U'Ú', U'u', 2}, {U'Ǔ', U'u', 3}, {U'Ù', U'u', 4}, {U'Ǖ', U'ü', 1}, {U'Ǘ', U'ü', 2}, {U'Ǚ', U'ü', 3}, {U'Ǜ', U'ü', 4},
    {U'Ü', U'ü', 0}, {U'Ê', U'ê', 0}, {U'Ế', U'ê', 2}, {U'Ề', U'ê', 4}, {U'Ḿ', U'm', 2}, {U'Ń', U'n', 2}, {U'Ň', U'n', 3}, {U'Ǹ', U'n', 4},
}};

constexpr char32_t kMacron = 0x0304;      // tone 1
constexpr char32_t kAcute = 0x0301;       // tone 2
constexpr char32_t kCaron = 0x030C;       // tone 3
constexpr char32_t kGrave = 0x0300;       // tone 4
constexpr char32_t kDiaeresis = 0x0308;   // u + U+0308 = ü
constexpr char32_t kCircumflex = 0x0302;  // e + U+0302 = ê

int combining_tone(char32_t c) {
  switch (c) {
    case kMacron: return 1;
    case kAcute: return 2;
    case kCaron: return 3;
    case kGrave: return 4;
    default: return 0;
  }
}

const Precomposed* find_precomposed(char32_t c) {
  const auto found = std::ranges::find(kPrecomposed, c, &Precomposed::composed);
  return found == kPrecomposed.end() ? nullptr : &*found;
}

}  // namespace

std::optional<char32_t> tone_marked_vowel(char32_t vowel, int tone) {
  if (std::u32string_view(U"aeiouü").find(vowel) == std::u32string_view::npos || tone < 1 || tone > 4) return std::nullopt;
  // Lower case comes first in the table.
  const auto found = std::ranges::find_if(kPrecomposed, [&](const Precomposed& p) { return p.base == vowel && p.tone == tone; });
  return found == kPrecomposed.end() ? std::nullopt : std::optional<char32_t>(found->composed);
}

namespace {

bool is_ascii_letter(char32_t c) { return (c >= U'a' && c <= U'z') || (c >= U'A' && c <= U'Z'); }

bool is_digit(char32_t c) { return c >= U'0' && c <= U'9'; }

// The letters that can carry a combining tone mark: the vowels (the interjections ḿ ň are not animated).
bool can_carry_tone(char32_t base) { return std::u32string_view(U"aeiouüê").find(base) != std::u32string_view::npos; }

// Appends one base letter in the normalized spelling: v for ü, lower case.
void append_letter(char32_t base, std::string& letters) {
  if (base == U'ü') {
    letters.push_back('v');
    return;
  }
  if (base >= U'A' && base <= U'Z') base = base - U'A' + U'a';
  append_utf8(base, letters);
}

}  // namespace

bool is_pinyin_code_point(char32_t c) {
  return is_ascii_letter(c) || is_digit(c) || find_precomposed(c) != nullptr || combining_tone(c) != 0 || c == kDiaeresis ||
         c == kCircumflex;
}

std::expected<SpelledSyllable, TextError> normalize_pinyin(std::string_view token, std::size_t column) {
  const auto fail = [&](std::string message) { return std::unexpected(TextError{std::string(token), column, std::move(message)}); };
  const auto decoded = decode_utf8(token);
  if (!decoded) return fail("invalid UTF-8");
  const std::vector<CodePoint>& code_points = *decoded;

  SpelledSyllable out;
  int mark_tone = 0;
  int number_tone = 0;
  char32_t previous = 0;  // the last base letter, lower case
  const auto set_mark = [&](int tone) -> std::expected<void, TextError> {
    if (mark_tone != 0) return fail("two tone marks");
    mark_tone = tone;
    return {};
  };
  for (std::size_t k = 0; k < code_points.size(); ++k) {
    const char32_t c = code_points[k].value;
    if (is_digit(c)) {
      if (k + 1 != code_points.size()) return fail("a tone number must end the syllable");
      if (c > U'5') return fail("tone number must be 1-5, or 0 for the neutral tone");
      number_tone = c == U'0' ? 5 : static_cast<int>(c - U'0');
      continue;
    }
    if (c == U':') {
      if (previous != U'u') return fail("':' only follows u (u: is ü)");
      out.letters.back() = 'v';
      previous = U'ü';
      continue;
    }
    if (const int tone = combining_tone(c); tone != 0) {
      if (!can_carry_tone(previous)) return fail("tone mark not on a vowel");
      if (auto ok = set_mark(tone); !ok) return std::unexpected(ok.error());
      continue;
    }
    if (c == kDiaeresis || c == kCircumflex) {
      const char32_t carrier = c == kDiaeresis ? U'u' : U'e';
      if (previous != carrier) return fail(c == kDiaeresis ? "diaeresis not on u" : "circumflex not on e");
      out.letters.pop_back();
      previous = c == kDiaeresis ? U'ü' : U'ê';
      append_letter(previous, out.letters);
      continue;
    }
    if (const Precomposed* p = find_precomposed(c)) {
      if (p->tone != 0) {
        if (auto ok = set_mark(p->tone); !ok) return std::unexpected(ok.error());
      }
      previous = p->base;
      append_letter(p->base, out.letters);
      continue;
    }
    if (!is_ascii_letter(c)) return fail("not a Mandarin syllable");
    append_letter(c, out.letters);
    previous = out.letters.back() == 'v' ? U'ü' : static_cast<char32_t>(out.letters.back());
  }
  if (mark_tone != 0 && number_tone != 0) return fail("tone mark and tone number together");
  if (out.letters.empty()) return fail("not a Mandarin syllable");
  out.tone = mark_tone != 0 ? mark_tone : number_tone != 0 ? number_tone : 5;
  return out;
}

std::expected<Syllable, TextError> parse_pinyin_syllable(std::string_view token, std::size_t column) {
  auto spelled = normalize_pinyin(token, column);
  if (!spelled) return std::unexpected(std::move(spelled.error()));
  auto parts = decompose(spelled->letters);
  if (!parts) return std::unexpected(TextError{std::string(token), column, std::move(parts.error())});

  Syllable s;
  s.source = std::string(token);
  s.column = column;
  s.tone = spelled->tone;
  s.pinyin = parts->pinyin + std::to_string(s.tone);
  s.initial = std::string(parts->initial);
  s.final_name = std::string(parts->final->name);
  if (!s.initial.empty()) s.phonemes.push_back(s.initial);
  std::string_view rest = parts->final->phonemes;
  while (!rest.empty()) {
    const auto space = rest.find(' ');
    s.phonemes.emplace_back(rest.substr(0, space));
    rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
  }
  return s;
}

}  // namespace fayin::text
