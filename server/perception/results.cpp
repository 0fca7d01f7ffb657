// A test's results per item, condition and overall, and the CSV exports of results and answers.
#include "perception/results.hpp"

#include "text/tone_marks.hpp"

#include <cstdio>
#include <map>

namespace fayin::perception {
namespace {

// What a cell collects before its figures are computed.
struct Tally {
  int answers = 0;
  int correct = 0;
  std::vector<int> scores;
  long long response_ms = 0;

  void add(const Answer& a, TestKind kind) {
    ++answers;
    response_ms += a.response_ms;
    if (kind == TestKind::discrimination)
      correct += a.correct ? 1 : 0;
    else
      scores.push_back(a.score);
  }

  Cell cell(TestKind kind) const {
    Cell c;
    c.answers = answers;
    if (answers == 0) return c;
    c.mean_response_ms = static_cast<double>(response_ms) / answers;
    if (kind == TestKind::discrimination)
      c.rate = wilson_interval(correct, answers);
    else
      c.ratings = summarize_ratings(scores);
    return c;
  }
};

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

class CsvWriter {
 public:
  CsvWriter& field(std::string_view value) {
    if (!first_) out_ += ',';
    first_ = false;
    out_ += csv_field(value);
    return *this;
  }
  CsvWriter& field(long long value) { return field(std::to_string(value)); }
  CsvWriter& row(std::initializer_list<std::string_view> fields) {
    for (std::string_view f : fields) field(f);
    return end();
  }
  CsvWriter& end() {
    out_ += "\r\n";
    first_ = true;
    return *this;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
  bool first_ = true;
};

std::string_view reference_of(const Item& item) { return item.recording.empty() ? "audio" : "recording"; }

// The columns after trials: correct, rate, low, high, mean_response_ms; after count: mean, sd, score_1..score_5,
// mean_response_ms.
constexpr int kPairFigures = 5;
constexpr int kRatingFigures = 3 + kMaxScore;

// The row's texts as a person reads them (text/tone_marks.hpp: "知道 zhī dào" for a text typed in Hanzi), then as
// they were typed when in Hanzi (else ""), last, so that the tone-numbered columns before them stay where programs
// find them: a_read, b_read, a_hanzi, b_hanzi | text_read, text_hanzi; empty for the rows of every item.
void read_fields(CsvWriter& w, TestKind kind, const Item* item) {
  const bool pairs = kind == TestKind::discrimination;
  w.field(item ? text::readable_text(item->a, item->a_hanzi) : "");
  if (pairs) w.field(item ? text::readable_text(item->b, item->b_hanzi) : "");
  w.field(item ? std::string_view(item->a_hanzi) : "");
  if (pairs) w.field(item ? std::string_view(item->b_hanzi) : "");
}

// The figures of a cell after its labels, then the row's readable texts.
void cell_fields(CsvWriter& w, TestKind kind, const Cell& c, const Item* item) {
  if (kind == TestKind::discrimination) {
    w.field(static_cast<long long>(c.answers));
    if (c.empty()) {
      for (int i = 0; i < kPairFigures; ++i) w.field("");
    } else {
      w.field(static_cast<long long>(c.rate.successes))
          .field(fixed(c.rate.rate, 4))
          .field(fixed(c.rate.low, 4))
          .field(fixed(c.rate.high, 4));
      w.field(fixed(c.mean_response_ms, 1));
    }
    read_fields(w, kind, item);
    w.end();
    return;
  }
  w.field(static_cast<long long>(c.ratings.count));
  if (c.empty()) {
    for (int i = 0; i < kRatingFigures; ++i) w.field("");
  } else {
    w.field(fixed(c.ratings.mean, 3)).field(c.ratings.count >= 2 ? fixed(c.ratings.sd, 3) : "");
    for (int n : c.ratings.histogram) w.field(static_cast<long long>(n));
    w.field(fixed(c.mean_response_ms, 1));
  }
  read_fields(w, kind, item);
  w.end();
}

// item, a, b | item, text, reference, recording: the labels of a row; "all" for every item.
void item_fields(CsvWriter& w, TestKind kind, const Item* item) {
  if (!item) {
    w.field("all").field("").field("");
    if (kind == TestKind::rating) w.field("");
    return;
  }
  w.field(static_cast<long long>(item->position + 1)).field(item->a);
  if (kind == TestKind::discrimination)
    w.field(item->b);
  else
    w.field(reference_of(*item)).field(item->recording);
}

}  // namespace

std::string csv_field(std::string_view value) {
  std::string text;
  if (!value.empty() && kFormulaStarts.find(value.front()) != std::string_view::npos) text = "'";
  text += value;
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

Results results(const Test& test, const std::vector<Answer>& answers) {
  const std::vector<Condition> conditions = test.conditions();
  const std::size_t c = conditions.size();
  std::map<std::int64_t, std::size_t> item_index;
  for (std::size_t i = 0; i < test.items.size(); ++i) item_index[test.items[i].id] = i;
  std::vector<Tally> per_item(test.items.size()), per_condition(c), per_cell(test.items.size() * c), per_rater(test.raters.size());
  std::map<std::int64_t, std::size_t> rater_index;
  for (std::size_t i = 0; i < test.raters.size(); ++i) rater_index[test.raters[i].user_id] = i;
  Tally overall;
  int counted = 0;
  for (const Answer& a : answers) {
    const auto item = item_index.find(a.item_id);
    std::size_t k = 0;
    while (k < c && !(conditions[k] == a.condition)) ++k;
    if (item == item_index.end() || k == c) continue;
    ++counted;
    per_item[item->second].add(a, test.kind);
    per_condition[k].add(a, test.kind);
    per_cell[item->second * c + k].add(a, test.kind);
    overall.add(a, test.kind);
    if (const auto rater = rater_index.find(a.rater_id); rater != rater_index.end()) per_rater[rater->second].add(a, test.kind);
  }
  Results r;
  r.answered = counted;
  r.expected = static_cast<int>(test.raters.size()) * test.trials_per_rater();
  for (std::size_t i = 0; i < test.items.size(); ++i) {
    ItemResults ir;
    ir.overall = per_item[i].cell(test.kind);
    for (std::size_t k = 0; k < c; ++k) ir.by_condition.push_back(per_cell[i * c + k].cell(test.kind));
    r.items.push_back(std::move(ir));
  }
  for (std::size_t k = 0; k < c; ++k) r.by_condition.push_back(per_condition[k].cell(test.kind));
  r.overall = overall.cell(test.kind);
  for (std::size_t i = 0; i < test.raters.size(); ++i)
    r.by_rater.push_back({test.raters[i].user_id, test.raters[i].name, per_rater[i].cell(test.kind)});
  return r;
}

std::string results_csv(const Test& test, const Results& results) {
  CsvWriter w;
  const TestKind kind = test.kind;
  if (kind == TestKind::discrimination)
    w.row({"item", "a", "b", "view", "model", "trials", "correct", "rate", "low", "high", "mean_response_ms", "a_read", "b_read", "a_hanzi",
           "b_hanzi"});
  else
    w.row({"item", "text", "reference", "recording", "view", "model", "count", "mean", "sd", "score_1", "score_2", "score_3", "score_4",
           "score_5", "mean_response_ms", "text_read", "text_hanzi"});
  const std::vector<Condition> conditions = test.conditions();
  for (std::size_t i = 0; i < test.items.size() && i < results.items.size(); ++i)
    for (std::size_t k = 0; k < conditions.size() && k < results.items[i].by_condition.size(); ++k) {
      item_fields(w, kind, &test.items[i]);
      w.field(to_string(conditions[k].view)).field(to_string(conditions[k].model));
      cell_fields(w, kind, results.items[i].by_condition[k], &test.items[i]);
    }
  for (std::size_t i = 0; i < test.items.size() && i < results.items.size(); ++i) {
    item_fields(w, kind, &test.items[i]);
    w.field("all").field("");
    cell_fields(w, kind, results.items[i].overall, &test.items[i]);
  }
  for (std::size_t k = 0; k < conditions.size() && k < results.by_condition.size(); ++k) {
    item_fields(w, kind, nullptr);
    w.field(to_string(conditions[k].view)).field(to_string(conditions[k].model));
    cell_fields(w, kind, results.by_condition[k], nullptr);
  }
  item_fields(w, kind, nullptr);
  w.field("all").field("all");
  cell_fields(w, kind, results.overall, nullptr);
  return w.take();
}

std::string answers_csv(const Test& test, const std::vector<Answer>& answers) {
  CsvWriter w;
  const bool pairs = test.kind == TestKind::discrimination;
  if (pairs)
    w.row({"answer", "rater", "rater_name", "trial", "item", "a", "b", "repetition", "view", "model", "shown_first", "first", "correct",
           "response_ms", "answered_s", "a_read", "b_read", "a_hanzi", "b_hanzi"});
  else
    w.row({"answer", "rater", "rater_name", "trial", "item", "text", "reference", "repetition", "view", "model", "score", "response_ms",
           "answered_s", "text_read", "text_hanzi"});
  std::map<std::int64_t, const Item*> items;
  for (const Item& i : test.items) items[i.id] = &i;
  for (const Answer& a : answers) {
    const auto item = items.find(a.item_id);
    if (item == items.end()) continue;
    const Rater* rater = test.rater(a.rater_id);
    w.field(static_cast<long long>(a.id)).field(static_cast<long long>(a.rater_id)).field(rater ? std::string_view(rater->name) : "");
    w.field(static_cast<long long>(a.trial)).field(static_cast<long long>(item->second->position + 1)).field(item->second->a);
    if (pairs)
      w.field(item->second->b);
    else
      w.field(reference_of(*item->second));
    w.field(static_cast<long long>(a.repetition + 1)).field(to_string(a.condition.view)).field(to_string(a.condition.model));
    if (pairs)
      w.field(a.shown_first).field(a.first).field(a.correct ? "1" : "0");
    else
      w.field(static_cast<long long>(a.score));
    w.field(static_cast<long long>(a.response_ms)).field(static_cast<long long>(a.answered_s));
    read_fields(w, test.kind, item->second);
    w.end();
  }
  return w.take();
}

}  // namespace fayin::perception
