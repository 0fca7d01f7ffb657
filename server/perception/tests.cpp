// Perception tests in the store: creation (every field checked, texts canonicalized, references found, seeds
// drawn), reading, deletion, a rater's progress through their seeded sequence, and immutable answers.
#include "perception/tests.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <exception>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "store/database.hpp"
#include "store/recordings.hpp"
#include "store/transaction.hpp"
#include "text/field_text.hpp"
#include "text/utf8.hpp"

namespace fayin::perception {
namespace {

PerceptionError bad_input(std::string message) { return {PerceptionError::Kind::bad_input, std::move(message)}; }
PerceptionError not_found(std::string message) { return {PerceptionError::Kind::not_found, std::move(message)}; }
PerceptionError failure(const store::StoreError& e) { return {PerceptionError::Kind::failure, e.message}; }

Result<store::Statement> prepare(store::Database& db, std::string_view sql) {
  auto stmt = db.prepare(sql);
  if (!stmt) return std::unexpected(failure(stmt.error()));
  return std::move(*stmt);
}

Result<bool> step(store::Statement& stmt) {
  auto row = stmt.step();
  if (!row) return std::unexpected(failure(row.error()));
  return *row;
}

Result<void> run(store::Statement& stmt) {
  auto done = stmt.run();
  if (!done) return std::unexpected(failure(done.error()));
  return {};
}

// C0 and C1 controls and DEL have no place in a name.
bool is_control(char32_t c) { return c < 0x20 || (c >= 0x7f && c < 0xa0); }

// The spaces a name of nothing else would be blank with: space, no-break space, ideographic space.
bool is_blank(char32_t c) { return c == ' ' || c == 0xa0 || c == 0x3000; }

Result<void> check_name(std::string_view name) {
  const auto decoded = text::decode_utf8(name);
  if (!decoded) return std::unexpected(bad_input("name: invalid UTF-8 at byte " + std::to_string(decoded.error() + 1)));
  for (const text::CodePoint& cp : *decoded)
    if (is_control(cp.value)) return std::unexpected(bad_input("name: control character at byte " + std::to_string(cp.byte_offset + 1)));
  const bool blank = std::all_of(decoded->begin(), decoded->end(), [](const text::CodePoint& cp) { return is_blank(cp.value); });
  if (decoded->empty() || blank)
    return std::unexpected(bad_input("name: 1-" + std::to_string(kMaxNameLength) + " characters are required"));
  if (decoded->size() > kMaxNameLength)
    return std::unexpected(
        bad_input("name: " + std::to_string(decoded->size()) + " characters, at most " + std::to_string(kMaxNameLength) + " are allowed"));
  return {};
}

// A text through the front end, tone-numbered ("zhi1 shi4"), and as typed when it had Hanzi, as records store theirs.
Result<text::FieldText> canonical(const std::string& field, std::string_view input) {
  auto parsed = text::tone_numbered_field(field, input, kMaxTextLength);
  if (!parsed) return std::unexpected(bad_input(std::move(parsed.error())));
  return std::move(*parsed);
}

template <typename T>
Result<void> check_names(std::string_view field, const std::vector<T>& values) {
  if (values.empty()) return std::unexpected(bad_input(std::string(field) + ": at least one is required"));
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (to_string(values[i]).empty()) return std::unexpected(bad_input(std::string(field) + "[" + std::to_string(i) + "]: unknown value"));
    if (std::find(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), values[i]) !=
        values.begin() + static_cast<std::ptrdiff_t>(i))
      return std::unexpected(
          bad_input(std::string(field) + "[" + std::to_string(i) + "]: '" + std::string(to_string(values[i])) + "' is given twice"));
  }
  return {};
}

// ["front","side"]: the names are fixed words, so no escaping is needed.
template <typename T>
std::string json_list(const std::vector<T>& values) {
  std::string out = "[";
  for (const T& v : values) out += (out.size() > 1 ? ",\"" : "\"") + std::string(to_string(v)) + "\"";
  return out + "]";
}

template <typename T, typename Parse>
std::vector<T> parse_list(std::string_view list, Parse&& parse) {
  std::vector<T> out;
  std::string word;
  for (char c : list) {
    if (c == '[' || c == ' ' || c == '"') continue;
    if (c == ',' || c == ']') {
      if (auto v = parse(word)) out.push_back(*v);
      word.clear();
      continue;
    }
    word += c;
  }
  return out;
}

// A number as short as it reads ("0.05", "4"), for messages.
std::string shortest(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// "1-5": the rating scale, as the messages name it.
std::string score_range() { return std::to_string(kMinScore) + "-" + std::to_string(kMaxScore); }

// count uniformly random seeds below 2^63 (stored as SQLite INTEGERs). std::random_device may throw when the
// system has no entropy source to open; that is a failure of this call, caught here, before any transaction.
Result<std::vector<std::uint64_t>> random_seeds(std::size_t count) {
  try {
    std::random_device device;
    std::vector<std::uint64_t> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint64_t high = device(), low = device();
      out.push_back(((high << 32) | (low & 0xffffffffu)) & 0x7fff'ffff'ffff'ffffULL);
    }
    return out;
  } catch (const std::exception& e) {
    return std::unexpected(PerceptionError{PerceptionError::Kind::failure, std::string("seeds: the random device failed: ") + e.what()});
  }
}

constexpr std::string_view kTestSelect =
    "SELECT t.id, t.name, t.kind, t.created_by, t.created_s, t.speaker_id, t.speed, t.repetitions, t.views, t.models,"
    " coalesce((SELECT s.provenance = 'estimate' FROM speakers s WHERE s.id = t.speaker_id), 1)"
    " FROM perception_tests t ";

Result<void> read_parts(store::Database& db, Test& t) {
  auto items = prepare(db,
                       "SELECT id, position, a, coalesce(b, ''), coalesce(recording, ''), a_hanzi, b_hanzi FROM perception_items"
                       " WHERE test_id = ?1 ORDER BY position");
  if (!items) return std::unexpected(items.error());
  items->bind(1, t.id);
  while (true) {
    auto row = step(*items);
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    t.items.push_back(Item{items->integer(0), static_cast<int>(items->integer(1)), items->text(2), items->text(3), items->text(4),
                           items->text(5), items->text(6)});
  }
  auto raters = prepare(db,
                        "SELECT r.user_id, coalesce(u.name, ''), r.seed,"
                        " (SELECT count(*) FROM perception_answers a WHERE a.test_id = r.test_id AND a.rater_id = r.user_id)"
                        " FROM perception_raters r LEFT JOIN users u ON u.id = r.user_id WHERE r.test_id = ?1 ORDER BY r.user_id");
  if (!raters) return std::unexpected(raters.error());
  raters->bind(1, t.id);
  while (true) {
    auto row = step(*raters);
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    t.raters.push_back(
        Rater{raters->integer(0), raters->text(1), static_cast<std::uint64_t>(raters->integer(2)), static_cast<int>(raters->integer(3))});
  }
  return {};
}

Result<std::vector<Test>> query_tests(store::Database& db, std::string_view where_order, std::int64_t id) {
  auto stmt = prepare(db, std::string(kTestSelect) + std::string(where_order));
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, id);  // a statement without ?1 ignores it
  std::vector<Test> out;
  while (true) {
    auto row = step(*stmt);
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    Test t;
    t.id = stmt->integer(0);
    t.name = stmt->text(1);
    t.kind = parse_kind(stmt->text(2)).value_or(TestKind::discrimination);
    t.created_by = stmt->integer(3);
    t.created_s = stmt->integer(4);
    t.speaker = stmt->text(5);
    t.speed = stmt->real(6);
    t.repetitions = static_cast<int>(stmt->integer(7));
    t.views = parse_list<View>(stmt->text(8), parse_view);
    t.models = parse_list<Model>(stmt->text(9), parse_model);
    t.speaker_estimated = stmt->integer(10) != 0;
    out.push_back(std::move(t));
  }
  for (Test& t : out)
    if (auto ok = read_parts(db, t); !ok) return std::unexpected(ok.error());
  return out;
}

// The checked items of a new test at their positions, texts tone-numbered and as typed when in Hanzi; each pair and
// each text at most once (by its pinyin: 是 and 事 are one text).
Result<std::vector<Item>> checked_items(const NewTest& test) {
  if (test.items.empty() || test.items.size() > kMaxItems)
    return std::unexpected(
        bad_input("items: 1-" + std::to_string(kMaxItems) + " items are required, not " + std::to_string(test.items.size())));
  std::vector<Item> out;
  std::set<std::pair<std::string, std::string>> seen;
  for (std::size_t i = 0; i < test.items.size(); ++i) {
    const std::string field = "items[" + std::to_string(i) + "]";
    const NewItem& given = test.items[i];
    Item item;
    item.position = static_cast<int>(i);
    if (test.kind == TestKind::discrimination) {
      auto a = canonical(field + ".a", given.a);
      if (!a) return std::unexpected(a.error());
      auto b = canonical(field + ".b", given.b);
      if (!b) return std::unexpected(b.error());
      if (a->tone_numbered == b->tone_numbered)
        return std::unexpected(bad_input(field + ".b: the same text as a ('" + a->tone_numbered + "')"));
      // {a, b} and {b, a} are the same pair: trials play both orders anyway.
      if (!seen.insert(std::minmax(a->tone_numbered, b->tone_numbered)).second)
        return std::unexpected(bad_input(field + ": the pair is given twice"));
      item.a = std::move(a->tone_numbered);
      item.b = std::move(b->tone_numbered);
      item.a_hanzi = std::move(a->hanzi);
      item.b_hanzi = std::move(b->hanzi);
    } else {
      if (!given.b.empty()) return std::unexpected(bad_input(field + ".b: a rating test's items are single texts"));
      auto text = canonical(field + ".text", given.a);
      if (!text) return std::unexpected(text.error());
      if (!seen.insert({text->tone_numbered, ""}).second)
        return std::unexpected(bad_input(field + ".text: '" + text->tone_numbered + "' is given twice"));
      item.a = std::move(text->tone_numbered);
      item.a_hanzi = std::move(text->hanzi);
    }
    out.push_back(std::move(item));
  }
  return out;
}

Result<void> check_raters(store::Database& db, const std::vector<std::int64_t>& raters) {
  if (raters.empty() || raters.size() > kMaxRaters)
    return std::unexpected(
        bad_input("raters: 1-" + std::to_string(kMaxRaters) + " user ids are required, not " + std::to_string(raters.size())));
  auto user = prepare(db, "SELECT role IN ('rater', 'teacher', 'admin') AND disabled = 0 FROM users WHERE id = ?1");
  if (!user) return std::unexpected(user.error());
  for (std::size_t i = 0; i < raters.size(); ++i) {
    const std::string field = "raters[" + std::to_string(i) + "]";
    if (std::find(raters.begin(), raters.begin() + static_cast<std::ptrdiff_t>(i), raters[i]) !=
        raters.begin() + static_cast<std::ptrdiff_t>(i))
      return std::unexpected(bad_input(field + ": " + std::to_string(raters[i]) + " is given twice"));
    user->reset();
    auto row = step(user->bind(1, raters[i]));
    if (!row) return std::unexpected(row.error());
    if (!*row || user->integer(0) == 0)
      return std::unexpected(bad_input(field + ": " + std::to_string(raters[i]) + " is not an enabled rater, teacher or admin"));
  }
  return {};
}

Result<void> check_speaker(store::Database& db, std::string_view speaker) {
  if (speaker.empty() || speaker.size() > kMaxSpeakerIdLength)
    return std::unexpected(bad_input("speaker: 1-" + std::to_string(kMaxSpeakerIdLength) + " characters are required"));
  auto stmt = prepare(db, "SELECT 1 FROM speakers WHERE id = ?1");
  if (!stmt) return std::unexpected(stmt.error());
  auto row = step(stmt->bind(1, speaker));
  if (!row) return std::unexpected(row.error());
  if (!*row) return std::unexpected(bad_input("speaker: no speaker '" + std::string(speaker.substr(0, kMaxSpeakerIdLength)) + "'"));
  return {};
}

Answer read_answer(const store::Statement& row) {
  Answer a;
  a.id = row.integer(0);
  a.test_id = row.integer(1);
  a.rater_id = row.integer(2);
  a.trial = static_cast<int>(row.integer(3));
  a.item_id = row.integer(4);
  a.repetition = static_cast<int>(row.integer(5));
  a.condition = {parse_view(row.text(6)).value_or(View::front), parse_model(row.text(7)).value_or(Model::paper)};
  a.shown_first = row.text(8);
  a.first = row.text(9);
  a.correct = row.integer(10) != 0;
  a.score = static_cast<int>(row.integer(11));
  a.response_ms = static_cast<int>(row.integer(12));
  a.answered_s = row.integer(13);
  return a;
}

constexpr std::string_view kAnswerSelect =
    "SELECT id, test_id, rater_id, trial, item_id, repetition, view, model, coalesce(shown_first, ''), coalesce(first, ''),"
    " coalesce(correct, 0), coalesce(score, 0), response_ms, answered_s FROM perception_answers ";

Result<std::vector<Answer>> query_answers(store::Database& db, std::string_view where_order, std::int64_t id) {
  auto stmt = prepare(db, std::string(kAnswerSelect) + std::string(where_order));
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, id);
  std::vector<Answer> out;
  while (true) {
    auto row = step(*stmt);
    if (!row) return std::unexpected(row.error());
    if (!*row) return out;
    out.push_back(read_answer(*stmt));
  }
}

// The trial indices the rater has answered, ascending.
Result<std::vector<int>> answered_trials(store::Database& db, std::int64_t test_id, std::int64_t rater_id) {
  auto stmt = prepare(db, "SELECT trial FROM perception_answers WHERE test_id = ?1 AND rater_id = ?2 ORDER BY trial");
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, test_id).bind(2, rater_id);
  std::vector<int> out;
  while (true) {
    auto row = step(*stmt);
    if (!row) return std::unexpected(row.error());
    if (!*row) return out;
    out.push_back(static_cast<int>(stmt->integer(0)));
  }
}

}  // namespace

std::string_view to_string(TestKind k) {
  switch (k) {
    case TestKind::discrimination: return "discrimination";
    case TestKind::rating: return "rating";
  }
  return "";
}

std::string_view to_string(View v) {
  switch (v) {
    case View::front: return "front";
    case View::side: return "side";
    case View::both: return "both";
    case View::mid: return "mid";
  }
  return "";
}

std::string_view to_string(Model m) {
  switch (m) {
    case Model::paper: return "paper";
    case Model::cm: return "cm";
    case Model::fitted: return "fitted";
  }
  return "";
}

std::optional<TestKind> parse_kind(std::string_view s) {
  for (TestKind k : {TestKind::discrimination, TestKind::rating})
    if (s == to_string(k)) return k;
  return std::nullopt;
}

std::optional<View> parse_view(std::string_view s) {
  for (View v : {View::front, View::side, View::both, View::mid})
    if (s == to_string(v)) return v;
  return std::nullopt;
}

std::optional<Model> parse_model(std::string_view s) {
  for (Model m : {Model::paper, Model::cm, Model::fitted})
    if (s == to_string(m)) return m;
  return std::nullopt;
}

std::vector<Condition> Test::conditions() const {
  std::vector<Condition> out;
  for (View v : views)
    for (Model m : models) out.push_back({v, m});
  return out;
}

int Test::trials_per_rater() const { return static_cast<int>(items.size() * views.size() * models.size()) * repetitions; }

const Rater* Test::rater(std::int64_t user_id) const {
  for (const Rater& r : raters)
    if (r.user_id == user_id) return &r;
  return nullptr;
}

std::vector<ScheduledTrial> trial_sequence(const Test& test, std::uint64_t seed) {
  const std::vector<Condition> conditions = test.conditions();
  const int c = static_cast<int>(conditions.size());
  std::vector<ScheduledTrial> out;
  if (c == 0) return out;
  const std::vector<Trial> order = trial_order(static_cast<int>(test.items.size()) * c, test.repetitions, seed);
  out.reserve(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Trial& t = order[i];
    out.push_back({static_cast<int>(i), t.item / c, t.repetition, conditions[static_cast<std::size_t>(t.item % c)], t.swapped});
  }
  return out;
}

Result<Test> PerceptionTests::create(const NewTest& test, std::int64_t actor_user_id, std::int64_t now_s) {
  auto id = add(test, actor_user_id, now_s);
  if (!id) return std::unexpected(id.error());
  return this->test(*id);
}

Result<std::int64_t> PerceptionTests::add(const NewTest& test, std::int64_t actor_user_id, std::int64_t now_s) {
  if (auto ok = check_name(test.name); !ok) return std::unexpected(ok.error());
  if (to_string(test.kind).empty()) return std::unexpected(bad_input("kind: 'discrimination' or 'rating' is required"));
  auto items = checked_items(test);
  if (!items) return std::unexpected(items.error());
  if (auto ok = check_names("views", test.views); !ok) return std::unexpected(ok.error());
  if (test.views.size() > kMaxTestViews)
    return std::unexpected(bad_input("views: " + std::to_string(test.views.size()) + " given, at most " + std::to_string(kMaxTestViews)));
  if (auto ok = check_names("models", test.models); !ok) return std::unexpected(ok.error());
  if (!(test.speed >= kMinSpeed && test.speed <= kMaxSpeed))
    return std::unexpected(bad_input("speed: " + shortest(test.speed) + " is not " + shortest(kMinSpeed) + "-" + shortest(kMaxSpeed)));
  if (test.repetitions < 1 || test.repetitions > kMaxTestRepetitions)
    return std::unexpected(
        bad_input("repetitions: " + std::to_string(test.repetitions) + " is not 1-" + std::to_string(kMaxTestRepetitions)));
  const std::size_t trials = items->size() * test.views.size() * test.models.size() * static_cast<std::size_t>(test.repetitions);
  if (trials > static_cast<std::size_t>(kMaxTrialsPerRater))
    return std::unexpected(bad_input("repetitions: " + std::to_string(items->size()) + " items x " +
                                     std::to_string(test.views.size() * test.models.size()) + " conditions x " +
                                     std::to_string(test.repetitions) + " repetitions = " + std::to_string(trials) +
                                     " trials per rater, at most " + std::to_string(kMaxTrialsPerRater) + " are allowed"));
  if (actor_user_id < 0) return std::unexpected(bad_input("actor: " + std::to_string(actor_user_id) + " is not a user id"));
  // Drawn before the transaction: nothing that can fail this way runs between BEGIN and COMMIT.
  auto seeds = random_seeds(test.raters.size());
  if (!seeds) return std::unexpected(seeds.error());

  std::int64_t id = 0;
  auto done = store::in_transaction(db_, failure, [&]() -> Result<void> {
    if (auto ok = check_speaker(db_, test.speaker); !ok) return ok;
    if (auto ok = check_raters(db_, test.raters); !ok) return ok;
    // What each of the speaker's recordings says, read once for every rating text.
    std::map<std::string, std::string> recordings;
    if (test.kind == TestKind::rating) {
      auto by_text = store::recordings_by_text(db_, test.speaker);
      if (!by_text) return std::unexpected(failure(by_text.error()));
      recordings = std::move(*by_text);
    }
    auto insert = prepare(db_,
                          "INSERT INTO perception_tests (name, kind, created_by, created_s, speaker_id, speed, repetitions, views, models)"
                          " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) RETURNING id");
    if (!insert) return std::unexpected(insert.error());
    const std::string views = json_list(test.views), models = json_list(test.models);
    insert->bind(1, std::string_view(test.name)).bind(2, to_string(test.kind)).bind(3, actor_user_id).bind(4, now_s);
    insert->bind(5, std::string_view(test.speaker)).bind(6, test.speed).bind(7, test.repetitions);
    insert->bind(8, std::string_view(views)).bind(9, std::string_view(models));
    auto row = step(*insert);
    if (!row) return std::unexpected(row.error());
    id = insert->integer(0);
    if (auto ok = run(*insert); !ok) return ok;
    auto item = prepare(db_,
                        "INSERT INTO perception_items (test_id, position, a, b, reference, recording, a_hanzi, b_hanzi)"
                        " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    if (!item) return std::unexpected(item.error());
    for (std::size_t i = 0; i < items->size(); ++i) {
      const Item& it = (*items)[i];
      item->reset();
      item->bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind(3, std::string_view(it.a));
      item->bind(7, std::string_view(it.a_hanzi)).bind(8, std::string_view(it.b_hanzi));
      if (test.kind == TestKind::discrimination) {
        item->bind(4, std::string_view(it.b)).bind_null(5).bind_null(6);
      } else {
        const auto recording = recordings.find(it.a);
        item->bind_null(4).bind(5, std::string_view(recording != recordings.end() ? "recording" : "audio"));
        if (recording != recordings.end())
          item->bind(6, std::string_view(recording->second));
        else
          item->bind_null(6);
      }
      if (auto ok = run(*item); !ok) return ok;
    }
    auto rater = prepare(db_, "INSERT INTO perception_raters (test_id, user_id, seed) VALUES (?1, ?2, ?3)");
    if (!rater) return std::unexpected(rater.error());
    for (std::size_t i = 0; i < test.raters.size(); ++i) {
      rater->reset();
      if (auto ok = run(rater->bind(1, id).bind(2, test.raters[i]).bind(3, static_cast<std::int64_t>((*seeds)[i]))); !ok) return ok;
    }
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return id;
}

Result<Test> PerceptionTests::test(std::int64_t test_id) {
  auto found = query_tests(db_, "WHERE t.id = ?1", test_id);
  if (!found) return std::unexpected(found.error());
  if (found->empty()) return std::unexpected(not_found("perception test " + std::to_string(test_id) + " not found"));
  return std::move(found->front());
}

Result<std::vector<Test>> PerceptionTests::list(std::optional<std::int64_t> created_by) {
  if (!created_by) return query_tests(db_, "ORDER BY t.id", 0);
  return query_tests(db_, "WHERE t.created_by = ?1 ORDER BY t.id", *created_by);
}

Result<std::vector<Candidate>> PerceptionTests::candidates() {
  auto stmt =
      prepare(db_, "SELECT id, name, role FROM users WHERE role IN ('rater', 'teacher', 'admin') AND disabled = 0 ORDER BY name, id");
  if (!stmt) return std::unexpected(stmt.error());
  std::vector<Candidate> out;
  while (true) {
    auto row = step(*stmt);
    if (!row) return std::unexpected(row.error());
    if (!*row) return out;
    out.push_back({stmt->integer(0), stmt->text(1), stmt->text(2)});
  }
}

Result<std::vector<Test>> PerceptionTests::rated_by(std::int64_t user_id) {
  return query_tests(db_, "WHERE t.id IN (SELECT test_id FROM perception_raters WHERE user_id = ?1) ORDER BY t.id", user_id);
}

Result<void> PerceptionTests::remove(std::int64_t test_id) {
  auto stmt = prepare(db_, "DELETE FROM perception_tests WHERE id = ?1");
  if (!stmt) return std::unexpected(stmt.error());
  if (auto ok = run(stmt->bind(1, test_id)); !ok) return ok;
  if (db_.changes() == 0) return std::unexpected(not_found("perception test " + std::to_string(test_id) + " not found"));
  return {};
}

Result<Progress> PerceptionTests::progress(const Test& test, std::int64_t rater_id) {
  const Rater* rater = test.rater(rater_id);
  if (!rater)
    return std::unexpected(
        not_found("perception test " + std::to_string(test.id) + ": user " + std::to_string(rater_id) + " is not a rater"));
  auto answered = answered_trials(db_, test.id, rater_id);
  if (!answered) return std::unexpected(answered.error());
  const std::vector<ScheduledTrial> sequence = trial_sequence(test, rater->seed);
  Progress p{static_cast<int>(answered->size()), static_cast<int>(sequence.size()), std::nullopt};
  // answered is ascending: the first index it lacks is the next trial.
  std::size_t next = 0;
  while (next < answered->size() && (*answered)[next] == static_cast<int>(next)) ++next;
  if (next < sequence.size()) p.next = sequence[next];
  return p;
}

Result<Answer> PerceptionTests::answer(const Test& test, std::int64_t rater_id, const NewAnswer& given, std::int64_t now_s) {
  const Rater* rater = test.rater(rater_id);
  if (!rater)
    return std::unexpected(
        not_found("perception test " + std::to_string(test.id) + ": user " + std::to_string(rater_id) + " is not a rater"));
  const std::vector<ScheduledTrial> sequence = trial_sequence(test, rater->seed);
  if (given.trial < 0 || given.trial >= static_cast<int>(sequence.size()))
    return std::unexpected(
        bad_input("trial: " + std::to_string(given.trial) + " is not 0-" + std::to_string(sequence.size() - 1) + " (the rater's trials)"));
  const ScheduledTrial& trial = sequence[static_cast<std::size_t>(given.trial)];
  const Item& item = test.items[static_cast<std::size_t>(trial.item)];
  if (given.response_ms < 0 || given.response_ms > kMaxResponse_ms)
    return std::unexpected(bad_input("response_ms: " + std::to_string(given.response_ms) + " is not 0-" + std::to_string(kMaxResponse_ms)));
  if (given.view && *given.view != trial.condition.view)
    return std::unexpected(bad_input("view: '" + std::string(to_string(*given.view)) + "' is not the trial's view ('" +
                                     std::string(to_string(trial.condition.view)) + "')"));
  Answer a;
  a.test_id = test.id;
  a.rater_id = rater_id;
  a.trial = given.trial;
  a.item_id = item.id;
  a.repetition = trial.repetition;
  a.condition = trial.condition;
  a.response_ms = given.response_ms;
  a.answered_s = now_s;
  if (test.kind == TestKind::discrimination) {
    if (given.score) return std::unexpected(bad_input("score: a discrimination trial is answered with first, not a score"));
    if (!given.first) return std::unexpected(bad_input("first: the text that played first is required"));
    // The rater may name either text as given or in any spelling the front end reads ("zhī" for "zhi1").
    auto first = canonical("first", *given.first);
    const std::string named = first ? first->tone_numbered : *given.first;
    if (named != item.a && named != item.b)
      return std::unexpected(
          bad_input("first: '" + given.first->substr(0, kMaxQuotedBytes) + "' is neither '" + item.a + "' nor '" + item.b + "'"));
    a.shown_first = trial.swapped ? item.b : item.a;
    a.first = named;
    a.correct = a.first == a.shown_first;
  } else {
    if (given.first) return std::unexpected(bad_input("first: a rating trial is answered with a score"));
    if (!given.score) return std::unexpected(bad_input("score: an integer " + score_range() + " is required"));
    if (*given.score < kMinScore || *given.score > kMaxScore)
      return std::unexpected(bad_input("score: " + std::to_string(*given.score) + " is not " + score_range()));
    a.score = *given.score;
  }

  // One statement decides: a trial answered already inserts nothing and returns no row (two answers to one
  // trial racing each other cannot both be taken, whatever the caller's locking).
  auto done = store::in_transaction(db_, failure, [&]() -> Result<void> {
    auto insert = prepare(db_,
                          "INSERT INTO perception_answers (test_id, rater_id, trial, item_id, repetition, view, model, shown_first,"
                          " first, correct, score, response_ms, answered_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)"
                          " ON CONFLICT (test_id, rater_id, trial) DO NOTHING RETURNING id");
    if (!insert) return std::unexpected(insert.error());
    insert->bind(1, a.test_id).bind(2, a.rater_id).bind(3, a.trial).bind(4, a.item_id).bind(5, a.repetition);
    insert->bind(6, to_string(a.condition.view)).bind(7, to_string(a.condition.model));
    if (test.kind == TestKind::discrimination) {
      insert->bind(8, std::string_view(a.shown_first)).bind(9, std::string_view(a.first)).bind(10, a.correct ? 1 : 0).bind_null(11);
    } else {
      insert->bind_null(8).bind_null(9).bind_null(10).bind(11, a.score);
    }
    insert->bind(12, a.response_ms).bind(13, a.answered_s);
    auto inserted = step(*insert);
    if (!inserted) return std::unexpected(inserted.error());
    if (!*inserted)
      return std::unexpected(PerceptionError{PerceptionError::Kind::conflict,
                                             "trial: " + std::to_string(given.trial) + " is answered already; answers cannot be changed"});
    a.id = insert->integer(0);
    return run(*insert);
  });
  if (!done) return std::unexpected(done.error());
  return a;
}

Result<std::vector<Answer>> PerceptionTests::answers(std::int64_t test_id) {
  return query_answers(db_, "WHERE test_id = ?1 ORDER BY rater_id, trial", test_id);
}

}  // namespace fayin::perception
