#pragma once
// The paper's §2 procedure over error records (docs/records.md): from attempts at target texts and what was
// heard instead, a confusion matrix of target vs produced initials, finals and tones, the fallible texts
// ranked by error rate, and the confusable pairs ranked by how often one was heard for the other; so that
// Tables 2 and 3 can be derived from a clinic's own records. Pure functions of their input; no store.
#include <cstdint>
#include <expected>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::records {

// One attempt: tone-numbered texts as records store them ("zhi1", "zi1"), the same number of syllables, and each as
// typed when it had Hanzi ("知道"; "" otherwise, ErrorRecord::target_hanzi).
struct Attempt {
  std::string target;
  std::string produced;
  std::string date;  // "YYYY-MM-DD"
  std::string target_hanzi = {};
  std::string produced_hanzi = {};
};

// The error kinds of one attempt, as ErrorRecord::kinds documents them (records.hpp), in that order:
// "retroflex", "initial", "final", "tone". Between i, -i[ɿ] and -i[ʅ] the final counts as heard right (the
// initial decides which vowel is heard: zhi heard as zi is the initial's error only). Empty when produced ==
// target. An error when either text does
// not parse or their syllable counts differ; the message names which.
std::expected<std::vector<std::string>, std::string> error_kinds(std::string_view target, std::string_view produced);

// Rows are target units, columns produced units, both over the same labels: the units that occur in the
// attempts, in the front end's order (initials as text::initials() lists them with "∅" for the zero initial
// first; finals as text::finals() lists them; tones "1".."5"). counts[r][c]: syllables with target labels[r]
// heard as labels[c]; the diagonal holds the correct ones.
struct Confusion {
  std::vector<std::string> labels;
  std::vector<std::vector<int>> counts;
};

// The texts of the analysis are counted by their tone-numbered pinyin; each also carries the Hanzi the attempts typed it
// in when they typed it one way only (zhi1 dao4 always as 知道), and "" when none did or they typed it two ways (shi4
// as 是 and as 事: which one a row stands for is not known).
struct TextRate {
  std::string text;  // the target, "zhi1"
  int attempts = 0;
  int errors = 0;     // attempts with produced != target
  double rate = 0.0;  // errors / attempts
  std::string hanzi = {};
};

// Two texts confused, in either direction: a < b (byte order).
struct PairCount {
  std::string a, b;
  int a_heard_as_b = 0;
  int b_heard_as_a = 0;
  int count = 0;  // the sum
  std::string a_hanzi = {};
  std::string b_hanzi = {};
};

// One ISO week ("2026-W50") of attempts, by the attempts' dates.
struct Week {
  std::string week;
  int attempts = 0;
  int errors = 0;
  std::map<std::string, int> by_kind;  // error kind -> attempts with that kind
};

// Per unit (an initial "zh", a final "-i[ʅ]", a tone "tone 3"): the weeks in which the unit was a target.
struct UnitTrend {
  std::string unit;
  std::vector<Week> weeks;  // ascending; attempts/errors count syllables with that target unit
};

struct Analysis {
  int attempts = 0;
  int errors = 0;
  Confusion initials, finals, tones;
  std::vector<TextRate> fallible_texts;     // errors > 0 only; by rate desc, then errors desc, then text
  std::vector<PairCount> confusable_pairs;  // by count desc, then a, then b
  std::vector<Week> weeks;                  // ascending
  std::vector<UnitTrend> units;             // units with at least one error, by errors desc, then unit
};

// Attempts that do not parse are skipped (records are checked when stored, so none should be).
Analysis analyse(std::span<const Attempt> attempts);

// "2026-W50" for a date "YYYY-MM-DD" (ISO 8601 week numbering); empty for a malformed date.
std::string iso_week(std::string_view date);

}  // namespace fayin::records
