#pragma once
// Perception tests over the store's tables of schema/006_perception.sql (docs/perception.md): a teacher's or an
// admin's configuration of a discrimination test (Table 2: confusable pairs) or a rating test (Table 3: texts
// with their reference), its raters each with a stored seed, every rater's trial sequence drawn from that seed
// (stats.hpp trial_order over items x conditions), and the raters' answers, which are immutable.
//
// Like records::Records: not thread-safe and takes no lock (the caller serializes every call on one Database
// with its own mutex); knows nothing of who may do what (the HTTP layer authorizes) and writes no audit entries.
// Times are Unix seconds passed in as now_s.
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "perception/stats.hpp"

namespace fayin::store {
class Database;
}

namespace fayin::perception {

struct PerceptionError {
  enum class Kind {
    bad_input,  // a field is malformed; the message names it: "items[2].b: the same text as a ('zhi1')"
    not_found,  // no such test, or the user is not one of its raters
    conflict,   // the trial is answered already
    failure,    // the store failed
  };
  Kind kind = Kind::failure;
  std::string message;  // one lower-case line naming the input
};

template <typename T>
using Result = std::expected<T, PerceptionError>;

// Limits, also checked by the schema's CHECK constraints.
inline constexpr std::size_t kMaxNameLength = 100;  // code points
inline constexpr std::size_t kMaxItems = 50;
inline constexpr std::size_t kMaxTextLength = 200;  // bytes of a text, as given and tone-numbered
inline constexpr std::size_t kMaxRaters = 100;
inline constexpr int kMaxTestRepetitions = 10;
inline constexpr double kMinSpeed = 0.05;
inline constexpr double kMaxSpeed = 4.0;
inline constexpr double kDefaultSpeed = 0.5;  // the paper's slowed-down playback for raters
inline constexpr int kMaxTrialsPerRater = 2000;
inline constexpr int kMaxResponse_ms = 3'600'000;
inline constexpr std::size_t kMaxSpeakerIdLength = 64;  // bytes, as schema/001_speakers.sql allows
inline constexpr std::size_t kMaxQuotedBytes = 64;      // of a rejected input quoted back in a message

enum class TestKind { discrimination, rating };
// The paper's three conditions (front, side, both side by side) and the midsagittal cutaway (docs/render.md), the
// view where the tongue shows; a test shows at most kMaxTestViews of them (schema/006_perception.sql).
enum class View { front, side, both, mid };
inline constexpr std::size_t kMaxTestViews = 3;
enum class Model { paper, cm, fitted };

std::string_view to_string(TestKind k);
std::string_view to_string(View v);
std::string_view to_string(Model m);
std::optional<TestKind> parse_kind(std::string_view s);
std::optional<View> parse_view(std::string_view s);
std::optional<Model> parse_model(std::string_view s);

// One cell of the results: a view with a model.
struct Condition {
  View view = View::front;
  Model model = Model::paper;
  bool operator==(const Condition&) const = default;
};

// A discrimination pair (a, b) or a rating text (a; b empty) with its reference: the name of the speaker's
// imported recording of the text (the rater sees that movement first), or empty for audio only. a and b are
// tone-numbered; a_hanzi and b_hanzi the same texts as typed when they had Hanzi ("知道"), else "" (and "" for every
// item stored before schema/014_perception_hanzi.sql).
struct Item {
  std::int64_t id = 0;
  int position = 0;  // 0-based, the index trial_order draws
  std::string a;
  std::string b;
  std::string recording;
  std::string a_hanzi = {};
  std::string b_hanzi = {};
  const std::string& text() const { return a; }
  const std::string& hanzi() const { return a_hanzi; }
};

struct Rater {
  std::int64_t user_id = 0;
  std::string name;        // the user's login name
  std::uint64_t seed = 0;  // < 2^63
  int answered = 0;
};

struct Test {
  std::int64_t id = 0;
  std::string name;
  TestKind kind = TestKind::discrimination;
  std::int64_t created_by = 0;
  std::int64_t created_s = 0;
  std::string speaker;
  bool speaker_estimated = true;  // the speaker's targets are estimates (or the speaker is gone), not recorded
  double speed = kDefaultSpeed;
  int repetitions = 1;
  std::vector<View> views;
  std::vector<Model> models;
  std::vector<Item> items;    // by position
  std::vector<Rater> raters;  // by user id

  // views x models, views outer: condition k of an item-condition pair.
  std::vector<Condition> conditions() const;
  int trials_per_rater() const;
  const Rater* rater(std::int64_t user_id) const;
};

// A user who may be made a rater: enabled, of role rater, teacher or admin.
struct Candidate {
  std::int64_t id = 0;
  std::string name;
  std::string role;
};

struct NewItem {
  std::string a;
  std::string b;  // discrimination: the pair's second text; rating: empty
};

struct NewTest {
  std::string name;
  TestKind kind = TestKind::discrimination;
  std::vector<NewItem> items;
  std::vector<View> views;
  std::vector<Model> models;
  std::string speaker = "default";
  double speed = kDefaultSpeed;
  int repetitions = 1;
  std::vector<std::int64_t> raters;  // user ids
};

// Trial index of a rater's sequence: trial_order(items x conditions, repetitions, seed), item-condition k being
// item k / C and condition k % C.
struct ScheduledTrial {
  int index = 0;
  int item = 0;  // position
  int repetition = 0;
  Condition condition;
  bool swapped = false;  // discrimination: b plays first
  bool operator==(const ScheduledTrial&) const = default;
};

std::vector<ScheduledTrial> trial_sequence(const Test& test, std::uint64_t seed);

struct Answer {
  std::int64_t id = 0;
  std::int64_t test_id = 0;
  std::int64_t rater_id = 0;
  int trial = 0;
  std::int64_t item_id = 0;
  int repetition = 0;
  Condition condition;
  std::string shown_first;  // discrimination: the text that played first; rating: empty
  std::string first;        // discrimination: the text the rater says came first
  bool correct = false;     // discrimination: first == shown_first
  int score = 0;            // rating: 1-5; discrimination: 0
  int response_ms = 0;
  std::int64_t answered_s = 0;
};

struct NewAnswer {
  int trial = 0;
  std::optional<std::string> first;  // discrimination
  std::optional<int> score;          // rating
  int response_ms = 0;
  std::optional<View> view;  // when given, must be the trial's
};

// A rater's place in their sequence.
struct Progress {
  int answered = 0;
  int total = 0;
  std::optional<ScheduledTrial> next;  // the first unanswered trial; nullopt when done
};

class PerceptionTests {
 public:
  explicit PerceptionTests(store::Database& db) : db_(db) {}

  // Checks every field (texts through the text front end, stored tone-numbered; raters enabled staff users;
  // the speaker in the store), draws each rater's seed (before the transaction: std::random_device may fail,
  // a failure), fixes each rating text's reference (store::recordings_by_text, read once) and stores it all in
  // one transaction. The new test's id.
  Result<std::int64_t> add(const NewTest& test, std::int64_t actor_user_id, std::int64_t now_s);
  // add, then the test as stored (test(id)).
  Result<Test> create(const NewTest& test, std::int64_t actor_user_id, std::int64_t now_s);
  Result<Test> test(std::int64_t test_id);
  // All tests (created_by nullopt) or one creator's, by id.
  Result<std::vector<Test>> list(std::optional<std::int64_t> created_by = std::nullopt);
  // The users a test may name as raters (enabled, of role rater, teacher or admin), by name.
  Result<std::vector<Candidate>> candidates();
  // The tests user_id rates, by id.
  Result<std::vector<Test>> rated_by(std::int64_t user_id);
  // The test with its items, raters and answers (cascade).
  Result<void> remove(std::int64_t test_id);

  // not_found when rater_id is not one of the test's raters.
  Result<Progress> progress(const Test& test, std::int64_t rater_id);
  // Stores the rater's answer to one of their unanswered trials: bad_input outside the sequence or for a field
  // that does not fit the trial, conflict when answered already (decided by the INSERT itself, ON CONFLICT DO
  // NOTHING, so two racing answers to one trial store one). correct is computed here.
  Result<Answer> answer(const Test& test, std::int64_t rater_id, const NewAnswer& answer, std::int64_t now_s);
  // Every answer of the test, by rater and trial.
  Result<std::vector<Answer>> answers(std::int64_t test_id);

 private:
  store::Database& db_;
};

}  // namespace fayin::perception
