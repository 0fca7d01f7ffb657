#pragma once
// The results of a perception test from its answers, laid out as the paper's tables: per item (Table 2's pairs,
// Table 3's texts), per condition of each item, per condition over all items, and overall; and the CSV exports
// of the results and of the answers (RFC 4180: a header row, CRLF line ends, fields quoted when they hold a
// comma, a quote or a line break; UTF-8; a field a spreadsheet would take for a formula prefixed with ').
// Pure functions of a Test and its answers.
//
// Every interval treats the trials it pools (of every rater and repetition) as independent, which they are
// not (one rater's answers are alike): it is narrower than the spread between raters. by_rater shows that
// spread.
#include <string>
#include <vector>

#include "perception/stats.hpp"
#include "perception/tests.hpp"

namespace fayin::perception {

// The answers of one cell. A discrimination cell's rate is correct of answers with its Wilson interval, a rating
// cell's ratings are the scores' summary; answers 0 is a cell without data (every figure is absent, not 0).
struct Cell {
  int answers = 0;
  Proportion rate;        // discrimination
  RatingSummary ratings;  // rating
  double mean_response_ms = 0.0;
  bool empty() const { return answers == 0; }
};

struct ItemResults {
  Cell overall;
  std::vector<Cell> by_condition;  // follows Test::conditions()
};

// One rater's answers over the whole test.
struct RaterResults {
  std::int64_t rater = 0;  // user id
  std::string name;
  Cell overall;
};

struct Results {
  int answered = 0;
  int expected = 0;                // raters x trials per rater
  std::vector<ItemResults> items;  // follows Test::items
  Cell overall;
  std::vector<Cell> by_condition;      // over every item
  std::vector<RaterResults> by_rater;  // follows Test::raters
  bool empty() const { return answered == 0; }
};

// Answers naming an item or a condition the test does not have are not counted.
Results results(const Test& test, const std::vector<Answer>& answers);

// One row per item x condition, then per item over every condition (view "all", model empty), then per condition
// over every item (item "all"), then the overall row. Discrimination columns: item,a,b,view,model,trials,
// correct,rate,low,high,mean_response_ms,a_read,b_read,a_hanzi,b_hanzi; rating: item,text,reference,recording,view,
// model,count,mean,sd,score_1..score_5,mean_response_ms,text_read,text_hanzi (_read: as a person reads the text;
// _hanzi: as typed when in Hanzi, else empty). item is the item's position + 1 (the paper's numbering). The figures of an
// empty cell are blank fields (trials or count 0); sd is blank below two scores. rate, low and high have 4
// decimals, mean and sd 3, mean_response_ms 1.
std::string results_csv(const Test& test, const Results& results);

// One row per answer, by rater and trial. Discrimination columns: answer,rater,rater_name,trial,item,a,b,
// repetition,view,model,shown_first,first,correct,response_ms,answered_s,a_read,b_read,a_hanzi,b_hanzi; rating:
// answer,rater,rater_name,trial,item,text,reference,repetition,view,model,score,response_ms,answered_s,text_read,
// text_hanzi. repetition is 1-based like item.
std::string answers_csv(const Test& test, const std::vector<Answer>& answers);

// The characters a spreadsheet reads a field that starts with as a formula (or, TAB and CR, strips before one).
inline constexpr std::string_view kFormulaStarts = "=+-@\t\r";

// A CSV field as RFC 4180 wants it: quoted (quotes doubled) when it holds a comma, a quote, CR or LF; and first
// prefixed with ' when it starts with one of kFormulaStarts, so that a text such as "=HYPERLINK(...)" in an
// export is shown as text and never run (OWASP's advice on CSV injection).
std::string csv_field(std::string_view value);

}  // namespace fayin::perception
