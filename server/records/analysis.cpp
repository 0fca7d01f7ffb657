// The paper's §2 (Zheng et al., "Chinese 3D articulatory movement synthesis and animation"): from annotated
// attempts of children, the fallible texts and the confusable pairs of Tables 2 and 3, and which initials,
// finals and tones were heard instead of which. Here over a clinic's error records (docs/records.md).
#include "records/analysis.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cstdio>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "text/finals.hpp"
#include "text/front_end.hpp"

namespace fayin::records {
namespace {

constexpr std::string_view kZeroInitial = "∅";
constexpr std::size_t kInitialCount = 22;  // the zero initial, then text::initials()' 21
constexpr std::size_t kFinalCount = 39;    // text::finals()
constexpr std::size_t kToneCount = 5;      // 1-4, 5 = neutral
constexpr std::size_t kUnitCount = kInitialCount + kFinalCount + kToneCount;

// Error kinds as bits, in the order ErrorRecord::kinds lists them.
enum Kind : unsigned { kRetroflex = 1u, kInitial = 2u, kFinal = 4u, kTone = 8u };
constexpr std::array<std::pair<Kind, std::string_view>, 4> kKindNames = {
    {{kRetroflex, "retroflex"}, {kInitial, "initial"}, {kFinal, "final"}, {kTone, "tone"}}};

// A syllable as indices: initial into {zero, text::initials()...}, final into text::finals(), tone 0-4.
struct Units {
  std::size_t initial = 0;
  std::size_t final = 0;
  std::size_t tone = 0;
};

struct ParsedText {
  std::string pinyin;  // tone-numbered, "zhi1 shi4": the text's one spelling, whatever was written
  std::vector<Units> syllables;
};

std::size_t initial_index(std::string_view initial) {
  if (initial.empty()) return 0;
  const auto all = text::initials();
  return static_cast<std::size_t>(std::ranges::find(all, initial) - all.begin()) + 1;
}

std::size_t final_index(std::string_view name) {
  const auto all = text::finals();
  return static_cast<std::size_t>(std::ranges::find(all, name, &text::Final::name) - all.begin());
}

std::string_view initial_name(std::size_t index) { return index == 0 ? kZeroInitial : text::initials()[index - 1]; }

// "target: "zhx1" at column 1: not a Mandarin syllable": format_error's line with which text it was.
std::string name_error(std::string_view which, const text::TextError& error) {
  constexpr std::string_view kPrefix = "text";
  std::string line = text::format_error(error);
  if (line.starts_with(kPrefix)) line.erase(0, kPrefix.size());
  return std::string(which) + line;
}

std::expected<ParsedText, std::string> parse(std::string_view which, std::string_view utf8) {
  const auto syllables = text::parse_text(utf8, nullptr);
  if (!syllables) return std::unexpected(name_error(which, syllables.error()));
  if (syllables->empty()) return std::unexpected(std::string(which) + ": no syllables");
  ParsedText parsed{text::to_tone_numbered(*syllables), {}};
  parsed.syllables.reserve(syllables->size());
  for (const text::Syllable& s : *syllables) {
    const Units units{initial_index(s.initial), final_index(s.final_name), static_cast<std::size_t>(s.tone - 1)};
    assert(units.initial < kInitialCount && units.final < kFinalCount && units.tone < kToneCount);
    parsed.syllables.push_back(units);
  }
  return parsed;
}

bool is_pair(std::string_view a, std::string_view b, std::string_view x, std::string_view y) {
  return (a == x && b == y) || (a == y && b == x);
}

// zh/z, ch/c, sh/s, and r for l, z or the zero initial (written y): the retroflex initials the paper's
// children could not form, and what they said instead.
bool is_retroflex_error(std::size_t target, std::size_t produced) {
  const std::string_view t = initial_name(target);
  const std::string_view p = initial_name(produced);
  if (is_pair(t, p, "zh", "z") || is_pair(t, p, "ch", "c") || is_pair(t, p, "sh", "s")) return true;
  const std::string_view other = t == "r" ? p : p == "r" ? t : std::string_view{};
  return other == "l" || other == "z" || other == kZeroInitial;
}

bool is_written_i(std::size_t final) {
  const std::string_view name = text::finals()[final].name;
  return name == "i" || name == "-i[ɿ]" || name == "-i[ʅ]";
}

// The final heard, for counting: the apical vowels and i are one letter i whose sound the initial decides
// (zhi heard as zi, ri as li, is the initial's error, not the final's), so between them the target's stands.
std::size_t heard_final(std::size_t target, std::size_t produced) {
  return is_written_i(target) && is_written_i(produced) ? target : produced;
}

unsigned kinds_of(const ParsedText& target, const ParsedText& produced) {
  assert(target.syllables.size() == produced.syllables.size());
  unsigned kinds = 0;
  for (std::size_t i = 0; i < target.syllables.size(); ++i) {
    const Units& t = target.syllables[i];
    const Units& p = produced.syllables[i];
    if (t.initial != p.initial) kinds |= is_retroflex_error(t.initial, p.initial) ? kRetroflex : kInitial;
    if (heard_final(t.final, p.final) != t.final) kinds |= kFinal;
    if (t.tone != p.tone) kinds |= kTone;
  }
  return kinds;
}

std::vector<std::string> kind_names(unsigned kinds) {
  std::vector<std::string> names;
  for (const auto& [bit, name] : kKindNames) {
    if (kinds & bit) names.emplace_back(name);
  }
  return names;
}

template <std::size_t N>
using Counts = std::array<std::array<int, N>, N>;

// The confusion over the units that occur, as target or as heard, in their inventory order.
template <std::size_t N, typename Name>
Confusion compress(const Counts<N>& counts, Name name) {
  std::vector<std::size_t> used;
  for (std::size_t u = 0; u < N; ++u) {
    bool occurs = false;
    for (std::size_t v = 0; v < N && !occurs; ++v) occurs = counts[u][v] > 0 || counts[v][u] > 0;
    if (occurs) used.push_back(u);
  }
  Confusion c;
  for (std::size_t u : used) {
    c.labels.emplace_back(name(u));
    std::vector<int>& row = c.counts.emplace_back();
    for (std::size_t v : used) row.push_back(counts[u][v]);
  }
  return c;
}

// Units numbered initials, then finals, then tones; named as UnitTrend::unit says.
std::string unit_name(std::size_t unit) {
  if (unit < kInitialCount) return std::string(initial_name(unit));
  if (unit < kInitialCount + kFinalCount) return std::string(text::finals()[unit - kInitialCount].name);
  return "tone " + std::to_string(unit - kInitialCount - kFinalCount + 1);
}

struct WeekTally {
  Week week;
  std::array<int, kUnitCount> unit_attempts{};
  std::array<int, kUnitCount> unit_errors{};
};

void tally_unit(WeekTally& w, std::size_t unit, bool wrong) {
  ++w.unit_attempts[unit];
  if (wrong) ++w.unit_errors[unit];
}

// Parses each distinct text once: records repeat the same few targets and dates many times.
class Cache {
 public:
  const ParsedText* text(const std::string& utf8) {
    auto [it, inserted] = texts_.try_emplace(utf8);
    if (inserted) {
      auto parsed = parse("text", utf8);
      if (parsed) it->second = std::move(*parsed);
    }
    return it->second.syllables.empty() ? nullptr : &it->second;
  }

  const std::string& week(const std::string& date) {
    auto [it, inserted] = weeks_.try_emplace(date);
    if (inserted) it->second = iso_week(date);
    return it->second;
  }

 private:
  std::unordered_map<std::string, ParsedText> texts_;  // no syllables: the text does not parse
  std::unordered_map<std::string, std::string> weeks_;
};

// The units with an error in some week, by errors desc, then name.
std::vector<UnitTrend> unit_trends(const std::map<std::string, WeekTally>& weeks) {
  std::vector<std::pair<int, UnitTrend>> ranked;  // errors, trend
  for (std::size_t u = 0; u < kUnitCount; ++u) {
    int errors = 0;
    UnitTrend trend{unit_name(u), {}};
    for (const auto& [name, w] : weeks) {
      if (w.unit_attempts[u] == 0) continue;
      trend.weeks.push_back({name, w.unit_attempts[u], w.unit_errors[u], {}});
      errors += w.unit_errors[u];
    }
    if (errors > 0) ranked.emplace_back(errors, std::move(trend));
  }
  std::ranges::sort(ranked,
                    [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second.unit < b.second.unit; });
  std::vector<UnitTrend> trends;
  for (auto& [_, trend] : ranked) trends.push_back(std::move(trend));
  return trends;
}

int parse_digits(std::string_view s) {
  int n = 0;
  for (char c : s) n = n * 10 + (c - '0');
  return n;
}

}  // namespace

std::expected<std::vector<std::string>, std::string> error_kinds(std::string_view target, std::string_view produced) {
  const auto t = parse("target", target);
  if (!t) return std::unexpected(t.error());
  const auto p = parse("produced", produced);
  if (!p) return std::unexpected(p.error());
  if (t->syllables.size() != p->syllables.size()) {
    return std::unexpected("produced: " + std::to_string(p->syllables.size()) + " syllables where the target has " +
                           std::to_string(t->syllables.size()));
  }
  return kind_names(kinds_of(*t, *p));
}

namespace {

// The Hanzi each tone-numbered text was typed in, where it was typed one way only.
class TypedHanzi {
 public:
  void add(const std::string& text, const std::string& hanzi) {
    if (hanzi.empty() || ambiguous_.contains(text)) return;
    const auto [at, added] = known_.emplace(text, hanzi);
    if (added || at->second == hanzi) return;
    known_.erase(at);
    ambiguous_.insert(text);
  }
  std::string of(const std::string& text) const {
    const auto at = known_.find(text);
    return at == known_.end() ? std::string() : at->second;
  }

 private:
  std::unordered_map<std::string, std::string> known_;
  std::unordered_set<std::string> ambiguous_;
};

}  // namespace

Analysis analyse(std::span<const Attempt> attempts) {
  Analysis result;
  TypedHanzi typed;
  Cache cache;
  Counts<kInitialCount> initials{};
  Counts<kFinalCount> finals{};
  Counts<kToneCount> tones{};
  std::unordered_map<std::string, TextRate> texts;
  std::map<std::pair<std::string, std::string>, PairCount> pairs;
  std::map<std::string, WeekTally> weeks;

  for (const Attempt& attempt : attempts) {
    const ParsedText* target = cache.text(attempt.target);
    const ParsedText* produced = cache.text(attempt.produced);
    if (!target || !produced || target->syllables.size() != produced->syllables.size()) continue;
    const bool wrong = target->pinyin != produced->pinyin;
    const unsigned kinds = wrong ? kinds_of(*target, *produced) : 0u;
    ++result.attempts;
    result.errors += wrong ? 1 : 0;
    typed.add(target->pinyin, attempt.target_hanzi);
    typed.add(produced->pinyin, attempt.produced_hanzi);

    for (std::size_t i = 0; i < target->syllables.size(); ++i) {
      const Units& t = target->syllables[i];
      const Units& p = produced->syllables[i];
      ++initials[t.initial][p.initial];
      ++finals[t.final][heard_final(t.final, p.final)];
      ++tones[t.tone][p.tone];
    }

    TextRate& rate = texts[target->pinyin];
    ++rate.attempts;
    rate.errors += wrong ? 1 : 0;
    if (wrong) {
      const bool target_first = target->pinyin < produced->pinyin;
      const std::string& a = target_first ? target->pinyin : produced->pinyin;
      const std::string& b = target_first ? produced->pinyin : target->pinyin;
      auto [it, _] = pairs.try_emplace({a, b}, PairCount{a, b});
      ++(target_first ? it->second.a_heard_as_b : it->second.b_heard_as_a);
      ++it->second.count;
    }

    const std::string& week = cache.week(attempt.date);
    if (week.empty()) continue;
    WeekTally& w = weeks[week];
    ++w.week.attempts;
    w.week.errors += wrong ? 1 : 0;
    for (const auto& [bit, name] : kKindNames) {
      if (kinds & bit) ++w.week.by_kind[std::string(name)];
    }
    for (std::size_t i = 0; i < target->syllables.size(); ++i) {
      const Units& t = target->syllables[i];
      const Units& p = produced->syllables[i];
      tally_unit(w, t.initial, p.initial != t.initial);
      tally_unit(w, kInitialCount + t.final, heard_final(t.final, p.final) != t.final);
      tally_unit(w, kInitialCount + kFinalCount + t.tone, p.tone != t.tone);
    }
  }

  result.initials = compress(initials, initial_name);
  result.finals = compress(finals, [](std::size_t f) { return text::finals()[f].name; });
  result.tones = compress(tones, [](std::size_t t) { return std::to_string(t + 1); });

  for (auto& [text, rate] : texts) {
    if (rate.errors == 0) continue;
    rate.text = text;
    rate.hanzi = typed.of(text);
    rate.rate = static_cast<double>(rate.errors) / rate.attempts;
    result.fallible_texts.push_back(std::move(rate));
  }
  std::ranges::sort(result.fallible_texts, [](const TextRate& a, const TextRate& b) {
    if (a.rate != b.rate) return a.rate > b.rate;
    if (a.errors != b.errors) return a.errors > b.errors;
    return a.text < b.text;
  });

  for (auto& [_, pair] : pairs) {
    pair.a_hanzi = typed.of(pair.a);
    pair.b_hanzi = typed.of(pair.b);
    result.confusable_pairs.push_back(std::move(pair));
  }
  // The map gave a, then b; a stable sort by count keeps that order among equal counts.
  std::ranges::stable_sort(result.confusable_pairs, std::ranges::greater{}, &PairCount::count);

  result.units = unit_trends(weeks);
  for (auto& [name, w] : weeks) {
    w.week.week = name;
    result.weeks.push_back(std::move(w.week));
  }
  return result;
}

std::string iso_week(std::string_view date) {
  using namespace std::chrono;
  constexpr std::size_t kLength = 10;  // YYYY-MM-DD
  if (date.size() != kLength || date[4] != '-' || date[7] != '-') return {};
  for (std::size_t i = 0; i < kLength; ++i) {
    if (i != 4 && i != 7 && (date[i] < '0' || date[i] > '9')) return {};
  }
  // Year 0 is refused: its first days belong to ISO year -1, which has no four-digit form.
  const int y = parse_digits(date.substr(0, 4));
  if (y == 0) return {};
  const year_month_day ymd{year{y}, month{static_cast<unsigned>(parse_digits(date.substr(5, 2)))},
                           day{static_cast<unsigned>(parse_digits(date.substr(8, 2)))}};
  if (!ymd.ok()) return {};  // 2026-02-30, month 13, day 0
  // ISO 8601: a week runs Monday to Sunday and belongs to the year of its Thursday.
  const sys_days d{ymd};
  const sys_days thursday = d - days{weekday{d}.iso_encoding() - 1} + days{3};
  const year iso_year = year_month_day{thursday}.year();
  const auto week = (thursday - sys_days{iso_year / January / 1}).count() / 7 + 1;
  char buf[32];  // room for any int, so that -Wformat-truncation has nothing to say
  std::snprintf(buf, sizeof buf, "%04d-W%02d", static_cast<int>(iso_year), static_cast<int>(week));
  return buf;
}

}  // namespace fayin::records
