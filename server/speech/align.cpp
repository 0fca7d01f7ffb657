// Monotone alignment of espeak-ng phoneme events to fayin's phoneme segments: a Levenshtein-style edit
// distance whose "match" step may consume one event and up to three phonemes (Wagner & Fischer 1974,
// with many-to-one substitutions), followed by fixed-proportion splitting and a clamping pass.
#include "speech/align.hpp"

#include "text/front_end.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string_view>

#include "speech/espeak_mnemonics.hpp"
#include "text/phoneme.hpp"

namespace fayin::speech {
namespace {

// Edit costs. A substitution costs less than a drop plus a skip so that an unexpected espeak phoneme
// in the right place still times the phoneme it stands for (shun: "o-" for @); a dropped glide costs
// less than a dropped sound so that yi's "j i" keeps i on the vowel.
constexpr float kMatchCost = 0;
constexpr float kSubstituteCost = 1.5F;
constexpr float kDropGlideCost = 0.5F;
constexpr float kDropCost = 1;
constexpr float kSkipCost = 1;
// The table covers at most three phonemes per espeak phoneme ("uei").
constexpr std::size_t kMaxCovered = 3;
// Bounds the alignment's memory (8 bytes a cell): a text of kMaxSpeakTextBytes needs about 2 M cells.
constexpr std::size_t kMaxCells = std::size_t{8} << 20;

struct Phone {
  std::string_view id;
  int syllable = 0;
};

struct Reading {
  std::string_view mnemonic;
  std::vector<std::string_view> ids;
};

// espeak_mnemonics() with each reading's ids split out.
const std::vector<Reading>& readings() {
  static const std::vector<Reading> parsed = [] {
    std::vector<Reading> out;
    for (const EspeakMnemonic& m : espeak_mnemonics()) {
      Reading r{m.mnemonic, {}};
      std::string_view rest = m.phonemes;
      while (!rest.empty()) {
        const std::size_t space = rest.find(' ');
        r.ids.push_back(rest.substr(0, space));
        rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
      }
      out.push_back(std::move(r));
    }
    return out;
  }();
  return parsed;
}

enum class Step : std::uint8_t { none, match, substitute, drop, skip };

struct Cell {
  float cost = std::numeric_limits<float>::infinity();
  Step step = Step::none;
  std::uint8_t covered = 0;  // phonemes consumed by a match
};

// One step of the cheapest path, in time order.
struct Op {
  Step step;
  std::size_t event;    // index into the speech events (match, substitute, drop)
  std::size_t phoneme;  // first phoneme (match, substitute, skip)
  std::size_t covered;
};

// A matched event and the phonemes [first, first + count) that share its interval.
struct Unit {
  double start_s;
  std::size_t event;  // index into all events, for finding the pauses after it
  std::size_t first;
  std::size_t count;
  bool timed;  // false for a phoneme espeak skipped, until it joins a neighbour
};

bool matches_reading(const Reading& r, const std::vector<Phone>& phones, std::size_t first) {
  if (first + r.ids.size() > phones.size()) return false;
  for (std::size_t k = 0; k < r.ids.size(); ++k) {
    if (phones[first + k].id != r.ids[k]) return false;
    if (phones[first + k].syllable != phones[first].syllable) return false;
  }
  return true;
}

// The cheapest monotone path from (0 phonemes, 0 events) to (all, all).
std::vector<Op> cheapest_path(const std::vector<Phone>& phones, const std::vector<std::string_view>& names) {
  const std::size_t n = phones.size();
  const std::size_t m = names.size();
  std::vector<Cell> cells((n + 1) * (m + 1));
  auto at = [&](std::size_t i, std::size_t j) -> Cell& { return cells[i * (m + 1) + j]; };
  // Ties go to the step relaxed first, except that a skip wins a tie: read back from the end, the
  // skipped phonemes then come as late as possible, so when espeak said less than the text, the events
  // time the text's beginning and the error names the first syllable left without one.
  auto relax = [&](std::size_t i, std::size_t j, float cost, Step step, std::size_t covered) {
    Cell& c = at(i, j);
    const bool better = step == Step::skip ? cost <= c.cost : cost < c.cost;
    if (better) c = {cost, step, static_cast<std::uint8_t>(covered)};
  };
  at(0, 0).cost = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    for (std::size_t j = 0; j <= m; ++j) {
      const float here = at(i, j).cost;
      if (j < m) {
        for (const Reading& r : readings()) {
          if (r.mnemonic == names[j] && matches_reading(r, phones, i))
            relax(i + r.ids.size(), j + 1, here + kMatchCost, Step::match, r.ids.size());
        }
        if (i < n) relax(i + 1, j + 1, here + kSubstituteCost, Step::substitute, 1);
        relax(i, j + 1, here + (is_espeak_glide(names[j]) ? kDropGlideCost : kDropCost), Step::drop, 0);
      }
      if (i < n) relax(i + 1, j, here + kSkipCost, Step::skip, 0);
    }
  }

  std::vector<Op> ops;
  for (std::size_t i = n, j = m; i > 0 || j > 0;) {
    const Cell& c = at(i, j);
    switch (c.step) {
      case Step::match:
      case Step::substitute:
        i -= c.covered;
        --j;
        ops.push_back({c.step, j, i, c.covered});
        break;
      case Step::drop:
        --j;
        ops.push_back({Step::drop, j, 0, 0});
        break;
      case Step::skip:
        --i;
        ops.push_back({Step::skip, 0, i, 1});
        break;
      case Step::none: return {};  // unreachable: every cell is reachable by drops and skips
    }
  }
  std::reverse(ops.begin(), ops.end());
  return ops;
}

// Nucleus-weighted shares of an interval (see align.hpp).
std::vector<double> weights(const std::vector<Phone>& phones, std::size_t first, std::size_t count) {
  auto is_high = [&](std::size_t k) { return text::is_high_vowel(phones[k].id); };
  std::optional<std::size_t> nucleus;
  for (std::size_t k = first; k < first + count && !nucleus; ++k) {
    if (text::is_vowel(phones[k].id) && !is_high(k)) nucleus = k;
  }
  for (std::size_t k = first + count; k-- > first && !nucleus;) {
    if (is_high(k)) nucleus = k;
  }
  std::vector<double> w(count, 1.0);
  if (nucleus) w[*nucleus - first] = kNucleusWeight;
  return w;
}

// The path's steps as slots in phoneme order: a timed unit per matched or substituted event, an
// untimed one per skipped phoneme. A dropped glide's time becomes the start of the next timed unit.
std::vector<Unit> slots_of(const std::vector<Op>& ops, const std::vector<std::string_view>& names, const std::vector<std::size_t>& speech,
                           const std::vector<double>& times, AlignReport& r) {
  std::vector<Unit> slots;
  std::optional<double> glide_start;
  for (const Op& op : ops) {
    switch (op.step) {
      case Step::drop: {
        const bool glide = is_espeak_glide(names[op.event]);
        ++(glide ? r.dropped_glides : r.dropped);
        if (glide && !glide_start) glide_start = times[speech[op.event]];
        break;
      }
      case Step::skip:
        ++r.inserted;
        slots.push_back({0, 0, op.phoneme, 1, false});
        break;
      case Step::match:
      case Step::substitute:
        (op.step == Step::match ? r.exact : r.substituted) += static_cast<int>(op.covered);
        slots.push_back({glide_start.value_or(times[speech[op.event]]), speech[op.event], op.phoneme, op.covered, true});
        glide_start.reset();
        break;
      case Step::none: break;
    }
  }
  return slots;
}

// Joins each run of skipped phonemes to a timed neighbour in its syllable: a vowel to a following unit
// that starts with a vowel (qiong's lost i goes with u, not with q), otherwise to the unit before,
// or after when there is none before. Fails with the run's first phoneme when its syllable has no unit.
std::expected<std::vector<Unit>, std::size_t> merge_skipped(std::vector<Unit> slots, const std::vector<Phone>& phones) {
  std::vector<Unit> units;
  for (std::size_t at = 0; at < slots.size();) {
    if (slots[at].timed) {
      units.push_back(slots[at++]);
      continue;
    }
    const std::size_t first = slots[at].first;
    const int syllable = phones[first].syllable;
    std::size_t end = at;
    while (end < slots.size() && !slots[end].timed && phones[slots[end].first].syllable == syllable) ++end;
    const std::size_t count = end - at;
    const bool before = !units.empty() && phones[units.back().first].syllable == syllable;
    const bool after = end < slots.size() && slots[end].timed && phones[slots[end].first].syllable == syllable;
    const bool vowel_pair = after && text::is_vowel(phones[first].id) && text::is_vowel(phones[slots[end].first].id);
    if (after && (vowel_pair || !before)) {
      slots[end].first = first;
      slots[end].count += count;
    } else if (before) {
      units.back().count += count;
    } else {
      return std::unexpected(first);
    }
    at = end;
  }
  return units;
}

struct Segments {
  std::vector<double> start;  // per phoneme, seconds
  std::vector<double> end;
};

// Each unit runs from its start to the next unit's start, or to the first pause after its event that
// comes before the next unit; the last to the first pause after it, else the end of the audio. The
// interval is then shared among the unit's phonemes by weight().
Segments split_units(const std::vector<Unit>& units, const std::vector<Phone>& phones, const std::vector<PhonemeEvent>& events,
                     const std::vector<double>& times, double audio_duration_s) {
  Segments out{std::vector<double>(phones.size()), std::vector<double>(phones.size())};
  for (std::size_t u = 0; u < units.size(); ++u) {
    const Unit& unit = units[u];
    const Unit* next = u + 1 < units.size() ? &units[u + 1] : nullptr;
    std::optional<double> pause;
    for (std::size_t e = unit.event + 1; e < (next ? next->event : events.size()) && !pause; ++e) {
      if (is_espeak_pause(events[e].name) && times[e] > unit.start_s) pause = times[e];
    }
    const double unit_end = next ? std::min(pause.value_or(next->start_s), next->start_s) : pause.value_or(audio_duration_s);
    const std::vector<double> w = weights(phones, unit.first, unit.count);
    double total = 0;
    for (double x : w) total += x;
    double t = unit.start_s;
    for (std::size_t k = 0; k < unit.count; ++k) {
      out.start[unit.first + k] = t;
      t += (unit_end - unit.start_s) * w[k] / total;
      out.end[unit.first + k] = t;
    }
  }
  return out;
}

// In order, each at least kMinSegmentS, within [0, duration]: push forward, then, if the last segment
// ends past the audio, pull back from its end. Requires phones * kMinSegmentS <= duration.
Segments fit_into(Segments s, double audio_duration_s) {
  const std::size_t n = s.start.size();
  for (std::size_t k = 0; k < n; ++k) {
    s.start[k] = std::max(s.start[k], k > 0 ? s.end[k - 1] : 0.0);
    s.end[k] = std::max(s.end[k], s.start[k] + kMinSegmentS);
  }
  if (n == 0 || s.end.back() <= audio_duration_s) return s;
  s.end.back() = audio_duration_s;
  for (std::size_t k = n; k-- > 0;) {
    s.start[k] = std::min(s.start[k], s.end[k] - kMinSegmentS);
    if (k > 0) s.end[k - 1] = std::min(s.end[k - 1], s.start[k]);
  }
  s.start.front() = std::max(s.start.front(), 0.0);  // only rounding can leave it below 0
  return s;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", s);
  return buf;
}

}  // namespace

std::expected<synth::Timeline, std::string> align_events(const std::vector<text::Syllable>& syllables,
                                                         const std::vector<PhonemeEvent>& events, double audio_duration_s) {
  AlignReport ignored;
  return align_events(syllables, events, audio_duration_s, ignored);
}

std::expected<synth::Timeline, std::string> align_events(const std::vector<text::Syllable>& syllables,
                                                         const std::vector<PhonemeEvent>& events, double audio_duration_s,
                                                         AlignReport& report) {
  const std::string prefix = "align: \"" + text::to_tone_numbered(syllables) + "\": ";
  auto fail = [&](const std::string& what) { return std::unexpected(prefix + what); };
  if (syllables.empty()) return std::unexpected(std::string("align: no syllables to time"));
  if (!std::isfinite(audio_duration_s) || audio_duration_s <= 0)
    return fail("audio duration " + seconds(audio_duration_s) + " is not positive");

  std::vector<Phone> phones;
  for (std::size_t s = 0; s < syllables.size(); ++s) {
    if (syllables[s].phonemes.empty())
      return fail("syllable " + std::to_string(s + 1) + " (\"" + syllables[s].pinyin + "\") has no phonemes");
    for (const std::string& id : syllables[s].phonemes) phones.push_back({id, static_cast<int>(s)});
  }

  // Event times clamped into the audio; the speech events are the ones that are not markers.
  std::vector<double> times(events.size());
  std::vector<std::size_t> speech;
  std::vector<std::string_view> names;
  for (std::size_t e = 0; e < events.size(); ++e) {
    if (!std::isfinite(events[e].start_s))
      return fail("event " + std::to_string(e + 1) + " (\"" + events[e].name + "\") has no finite time");
    times[e] = std::clamp(events[e].start_s, 0.0, audio_duration_s);
    if (is_espeak_marker(events[e].name)) continue;
    speech.push_back(e);
    names.push_back(events[e].name);
  }
  if (speech.empty()) return fail("espeak reported no phoneme events");
  if ((phones.size() + 1) * (speech.size() + 1) > kMaxCells)
    return fail(std::to_string(phones.size()) + " phonemes and " + std::to_string(speech.size()) + " events are too many to align");
  if (static_cast<double>(phones.size()) * kMinSegmentS > audio_duration_s)
    return fail(std::to_string(phones.size()) + " phonemes do not fit in " + seconds(audio_duration_s));

  AlignReport r;
  const std::vector<Unit> slots = slots_of(cheapest_path(phones, names), names, speech, times, r);
  const auto units = merge_skipped(slots, phones);
  if (!units) {
    const auto s = static_cast<std::size_t>(phones[units.error()].syllable);
    return fail("syllable " + std::to_string(s + 1) + " (\"" + syllables[s].pinyin + "\") got no espeak phoneme event");
  }
  if (static_cast<double>(r.exact) < kMinExactFraction * static_cast<double>(phones.size()))
    return fail("only " + std::to_string(r.exact) + " of " + std::to_string(phones.size()) + " phonemes match espeak's events");

  const Segments segments = fit_into(split_units(*units, phones, events, times, audio_duration_s), audio_duration_s);
  synth::Timeline timeline;
  timeline.duration_s = audio_duration_s;
  for (std::size_t k = 0; k < phones.size(); ++k) {
    const double start = segments.start[k];
    const double end = segments.end[k];
    timeline.phonemes.push_back({std::string(phones[k].id), start, end, (start + end) / 2, phones[k].syllable});
  }
  report = r;
  return timeline;
}

}  // namespace fayin::speech
