#include "api/perception_routes.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "api/json_fields.hpp"
#include "api/route_helpers.hpp"
#include "perception/results.hpp"
#include "perception/tests.hpp"

// Audit entries: (create, perception_test, id), (delete, perception_test, id) and (answer, perception_answer,
// answer id), with the acting user's id. Reads are not audited: a perception test holds no child's data.
namespace fayin::api {
namespace {

using nlohmann::json;
namespace pt = perception;

// What a test's id names in messages ("perception test 7: no such id").
constexpr std::string_view kWhat = "perception test";

// One place maps a perception failure to HTTP (perception/tests.hpp).
ApiResponse perception_error(const pt::PerceptionError& e) { return error_answer(e); }

// JSON shapes (docs/perception.md) ---------------------------------------------------------------------------

template <typename T>
json names(const std::vector<T>& values) {
  json out = json::array();
  for (const T& v : values) out.push_back(pt::to_string(v));
  return out;
}

json reference_json(const pt::Item& item) {
  if (item.recording.empty()) return {{"kind", "audio"}};
  return {{"kind", "recording"}, {"recording", item.recording}};
}

json items_json(const pt::Test& t) {
  json out = json::array();
  for (const pt::Item& i : t.items) {
    if (t.kind == pt::TestKind::discrimination)
      out.push_back({{"id", i.id}, {"a", i.a}, {"b", i.b}, {"a_hanzi", i.a_hanzi}, {"b_hanzi", i.b_hanzi}});
    else
      out.push_back({{"id", i.id}, {"text", i.text()}, {"hanzi", i.hanzi()}, {"reference", reference_json(i)}});
  }
  return out;
}

// What a test's full form and its summary (a list's entry) both show.
json test_head_json(const pt::Test& t) {
  return {{"id", t.id},
          {"name", t.name},
          {"kind", pt::to_string(t.kind)},
          {"created_by", t.created_by},
          {"created_s", t.created_s},
          {"speaker", t.speaker},
          {"views", names(t.views)},
          {"models", names(t.models)},
          {"trials_per_rater", t.trials_per_rater()}};
}

json test_json(const pt::Test& t) {
  json raters = json::array();
  for (const pt::Rater& r : t.raters)
    raters.push_back({{"id", r.user_id}, {"name", r.name}, {"answered", r.answered}, {"total", t.trials_per_rater()}});
  json out = test_head_json(t);
  out.update({{"speaker_estimated", t.speaker_estimated},
              {"speed", t.speed},
              {"repetitions", t.repetitions},
              {"items", items_json(t)},
              {"raters", std::move(raters)}});
  return out;
}

int answered_of(const pt::Test& t) {
  int n = 0;
  for (const pt::Rater& r : t.raters) n += r.answered;
  return n;
}

json summary_json(const pt::Test& t) {
  json out = test_head_json(t);
  out.update({{"item_count", t.items.size()},
              {"rater_count", t.raters.size()},
              {"answered", answered_of(t)},
              {"expected", static_cast<int>(t.raters.size()) * t.trials_per_rater()}});
  return out;
}

json trial_json(const pt::Test& t, const pt::ScheduledTrial& trial) {
  const pt::Item& item = t.items[static_cast<std::size_t>(trial.item)];
  json j = {{"index", trial.index},
            {"item", item.id},
            {"repetition", trial.repetition},
            {"view", pt::to_string(trial.condition.view)},
            {"model", pt::to_string(trial.condition.model)},
            {"speaker", t.speaker},
            {"speed", t.speed},
            {"kind", pt::to_string(t.kind)}};
  if (t.kind == pt::TestKind::discrimination) {
    j["texts"] = {item.a, item.b};
    j["texts_hanzi"] = {item.a_hanzi, item.b_hanzi};  // as typed when in Hanzi, else "": what the rater is told
    j["play"] = trial.swapped ? json{item.b, item.a} : json{item.a, item.b};
  } else {
    j["text"] = item.text();
    j["hanzi"] = item.hanzi();
    j["reference"] = reference_json(item);
  }
  return j;
}

// An answer as its rater gets it back: what they answered, not whether it was right nor what played first
// (feedback would teach a rater during the test; results and answers.csv carry both).
json answer_json(const pt::Test& t, const pt::Answer& a) {
  json j = {{"id", a.id},
            {"test", a.test_id},
            {"rater", a.rater_id},
            {"trial", a.trial},
            {"item", a.item_id},
            {"repetition", a.repetition},
            {"view", pt::to_string(a.condition.view)},
            {"model", pt::to_string(a.condition.model)},
            {"response_ms", a.response_ms},
            {"answered_s", a.answered_s}};
  if (t.kind == pt::TestKind::discrimination)
    j["first"] = a.first;
  else
    j["score"] = a.score;
  return j;
}

// A cell of the results, or its empty form: a cell without answers has no figures at all, not zeros.
json cell_json(pt::TestKind kind, const pt::Cell& c) {
  if (kind == pt::TestKind::discrimination) {
    if (c.empty()) return {{"trials", 0}, {"empty", true}};
    return {{"trials", c.answers}, {"correct", c.rate.successes}, {"rate", c.rate.rate},
            {"low", c.rate.low},   {"high", c.rate.high},         {"mean_response_ms", c.mean_response_ms}};
  }
  if (c.empty()) return {{"count", 0}, {"empty", true}};
  // One score has no spread: null, not 0.
  return {{"count", c.ratings.count},
          {"mean", c.ratings.mean},
          {"sd", c.ratings.count >= 2 ? json(c.ratings.sd) : json(nullptr)},
          {"histogram", c.ratings.histogram},
          {"mean_response_ms", c.mean_response_ms}};
}

json results_json(const pt::Test& t, const pt::Results& r) {
  json conditions = json::array();
  for (const pt::Condition& c : t.conditions()) conditions.push_back({{"view", pt::to_string(c.view)}, {"model", pt::to_string(c.model)}});
  const auto cells = [&](const std::vector<pt::Cell>& list) {
    json out = json::array();
    for (const pt::Cell& c : list) out.push_back(cell_json(t.kind, c));
    return out;
  };
  json items = json::array();
  for (std::size_t i = 0; i < t.items.size() && i < r.items.size(); ++i) {
    const pt::Item& item = t.items[i];
    json j = {{"item", item.id}};
    if (t.kind == pt::TestKind::discrimination) {
      j["a"] = item.a;
      j["b"] = item.b;
      j["a_hanzi"] = item.a_hanzi;
      j["b_hanzi"] = item.b_hanzi;
    } else {
      j["text"] = item.text();
      j["hanzi"] = item.hanzi();
      j["reference"] = reference_json(item);
    }
    j["overall"] = cell_json(t.kind, r.items[i].overall);
    j["by_condition"] = cells(r.items[i].by_condition);
    items.push_back(std::move(j));
  }
  json out = {{"test", test_json(t)},
              {"answered", r.answered},
              {"expected", r.expected},
              {"empty", r.empty()},
              {"estimated_targets", t.speaker_estimated},
              {"conditions", std::move(conditions)},
              {t.kind == pt::TestKind::discrimination ? "pairs" : "texts", std::move(items)},
              {"overall", cell_json(t.kind, r.overall)},
              {"by_condition", cells(r.by_condition)}};
  // Each rater's rate over the whole test, so that the spread between raters (which the pooled intervals do
  // not show) can be seen.
  if (t.kind == pt::TestKind::discrimination) {
    json by_rater = json::array();
    for (const pt::RaterResults& rr : r.by_rater) {
      json j = {{"rater", rr.rater}, {"name", rr.name}};
      if (rr.overall.empty()) {
        j["trials"] = 0;
        j["empty"] = true;
      } else {
        j["trials"] = rr.overall.answers;
        j["correct"] = rr.overall.rate.successes;
        j["rate"] = rr.overall.rate.rate;
      }
      by_rater.push_back(std::move(j));
    }
    out["by_rater"] = std::move(by_rater);
  }
  return out;
}

// Bodies -----------------------------------------------------------------------------------------------------

std::expected<pt::NewTest, ApiResponse> new_test(const json& body) {
  JsonFields f(body, "", {"name", "kind", "items", "views", "models", "speaker", "speed", "repetitions", "raters"});
  const auto name = f.text("name");
  const auto kind_name = f.text("kind");
  if (!f.ok()) return std::unexpected(f.error());
  const auto kind = pt::parse_kind(*kind_name);
  if (!kind) return std::unexpected(invalid("kind: 'discrimination' or 'rating' is required"));
  const json* items = f.array("items");
  const auto views = f.names<pt::View>("views", pt::parse_view, "front, side, both, mid");
  const auto models = f.names<pt::Model>("models", pt::parse_model, "paper, cm, fitted");
  const auto speaker = f.text("speaker", false);
  const auto speed = f.number("speed", pt::kMinSpeed, pt::kMaxSpeed, false);
  const auto repetitions = f.integer("repetitions", 1, pt::kMaxTestRepetitions, false);
  const auto raters = f.ids("raters");
  if (!f.ok()) return std::unexpected(f.error());
  // A rater's page makes each trial's clip with POST /api/v1/clips, which cannot make `fitted` clips: that model's
  // dominance is learned offline by `fayin eval` and not stored. A test of it could be created but never taken.
  if (std::ranges::find(*models, pt::Model::fitted) != models->end())
    return std::unexpected(
        invalid("models: 'fitted' clips cannot be made by the server (its dominance is learned offline "
                "by fayin eval and not stored); use paper or cm"));
  if (items->empty() || items->size() > pt::kMaxItems)
    return std::unexpected(invalid(fmt::format("items: 1-{} items are required, not {}", pt::kMaxItems, items->size())));
  pt::NewTest t;
  t.name = *name;
  t.kind = *kind;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const std::string at = fmt::format("items[{}]", i);
    if (*kind == pt::TestKind::discrimination) {
      JsonFields item((*items)[i], at, {"a", "b"});
      const auto a = item.text("a");
      const auto b = item.text("b");
      if (!item.ok()) return std::unexpected(item.error());
      t.items.push_back({*a, *b});
    } else {
      JsonFields item((*items)[i], at, {"text"});
      const auto text = item.text("text");
      if (!item.ok()) return std::unexpected(item.error());
      t.items.push_back({*text, ""});
    }
  }
  t.views = *views;
  t.models = *models;
  t.speaker = speaker.value_or("default");
  t.speed = speed.value_or(pt::kDefaultSpeed);
  t.repetitions = static_cast<int>(repetitions.value_or(1));
  t.raters = *raters;
  return t;
}

std::expected<pt::NewAnswer, ApiResponse> new_answer(const json& body) {
  JsonFields f(body, "", {"trial", "first", "score", "response_ms", "view"});
  const auto trial = f.integer("trial", 0, pt::kMaxTrialsPerRater - 1);
  const auto first = f.text("first", false);
  const auto score = f.integer("score", pt::kMinScore, pt::kMaxScore, false);
  const auto response_ms = f.integer("response_ms", 0, pt::kMaxResponse_ms);
  const auto view_name = f.text("view", false);
  if (!f.ok()) return std::unexpected(f.error());
  pt::NewAnswer a;
  a.trial = static_cast<int>(*trial);
  a.first = first;
  if (score) a.score = static_cast<int>(*score);
  a.response_ms = static_cast<int>(*response_ms);
  if (view_name) {
    a.view = pt::parse_view(*view_name);
    if (!a.view) return std::unexpected(invalid("view: one of front, side, both, mid is required"));
  }
  return a;
}

ApiResponse csv(std::string body, std::string filename) {
  ApiResponse r{.status = 200, .content_type = "text/csv; charset=utf-8", .body = std::move(body), .headers = {}};
  r.headers.emplace_back("Content-Disposition", fmt::format("attachment; filename=\"{}\"", filename));
  return r;
}

// The handlers -----------------------------------------------------------------------------------------------

class PerceptionHandlers {
 public:
  explicit PerceptionHandlers(PerceptionServices s) : s_(s) {}

  // GET /perception-tests: an admin's: all; a teacher's: their own.
  ApiResponse list_tests(const auth::Session& session, const ApiRequest&) {
    std::lock_guard lock(mutex());
    auto list = pt::PerceptionTests(db()).list(is_teacher(session) ? std::optional(session.user.id) : std::nullopt);
    if (!list) return perception_error(list.error());
    json out = json::array();
    for (const pt::Test& t : *list) out.push_back(summary_json(t));
    return private_json(200, {{"tests", std::move(out)}});
  }

  ApiResponse create_test(const auth::Session& session, const ApiRequest& req) {
    auto test = read_body(req, new_test);
    if (!test) return test.error();
    std::lock_guard lock(mutex());
    pt::PerceptionTests tests(db());
    auto id = audited(
        db(), audit_as(session, req, "create", "perception_test"), [](std::int64_t made) { return made; },
        [&] { return tests.add(*test, session.user.id, now_s()); }, perception_error);
    if (!id) return id.error();
    auto made = tests.test(*id);
    if (!made) return perception_error(made.error());
    return created(fmt::format("/api/v1/perception-tests/{}", made->id), {{"test", test_json(*made)}});
  }

  ApiResponse test(const auth::Session& session, const ApiRequest& req) {
    return with_test(session, req, [](const pt::Test& test) { return private_json(200, {{"test", test_json(test)}}); });
  }

  ApiResponse delete_test(const auth::Session& session, const ApiRequest& req) {
    return with_test(session, req, [&](const pt::Test& test) {
      auto removed = audited(
          db(), audit_as(session, req, "delete", "perception_test"), test.id, [&] { return pt::PerceptionTests(db()).remove(test.id); },
          perception_error);
      if (!removed) return removed.error();
      return no_content();
    });
  }

  // GET /perception-raters: whom a test may name as raters, so that a teacher (who cannot list users) picks
  // them by name.
  ApiResponse raters(const auth::Session&, const ApiRequest&) {
    std::lock_guard lock(mutex());
    auto candidates = pt::PerceptionTests(db()).candidates();
    if (!candidates) return perception_error(candidates.error());
    json out = json::array();
    for (const pt::Candidate& c : *candidates) out.push_back({{"id", c.id}, {"name", c.name}, {"role", c.role}});
    return private_json(200, {{"raters", std::move(out)}});
  }

  // GET /me/perception-tests: the tests the caller rates, with their progress.
  ApiResponse my_tests(const auth::Session& session, const ApiRequest&) {
    std::lock_guard lock(mutex());
    auto list = pt::PerceptionTests(db()).rated_by(session.user.id);
    if (!list) return perception_error(list.error());
    json out = json::array();
    for (const pt::Test& t : *list) {
      const pt::Rater* me = t.rater(session.user.id);
      out.push_back({{"id", t.id},
                     {"name", t.name},
                     {"kind", pt::to_string(t.kind)},
                     {"answered", me ? me->answered : 0},
                     {"total", t.trials_per_rater()}});
    }
    return private_json(200, {{"tests", std::move(out)}});
  }

  // GET /perception-tests/{id}/next: the caller's first unanswered trial (a rater resumes where they stopped).
  ApiResponse next(const auth::Session& session, const ApiRequest& req) {
    return with_rated_test(session, req, [&](const pt::Test& test) {
      auto progress = pt::PerceptionTests(db()).progress(test, session.user.id);
      if (!progress) return not_found_as(progress.error(), test.id);
      json out = {{"done", !progress->next}, {"answered", progress->answered}, {"total", progress->total}};
      if (progress->next) out["trial"] = trial_json(test, *progress->next);
      return private_json(200, out);
    });
  }

  // POST /perception-tests/{id}/answers: the caller's answer to one of their unanswered trials.
  ApiResponse answer(const auth::Session& session, const ApiRequest& req) {
    auto given = read_body(req, new_answer);
    if (!given) return given.error();
    return with_rated_test(session, req, [&](const pt::Test& test) {
      pt::PerceptionTests tests(db());
      auto stored = audited(
          db(), audit_as(session, req, "answer", "perception_answer"), id_of,
          [&] { return tests.answer(test, session.user.id, *given, now_s()); },
          [&](const pt::PerceptionError& e) { return not_found_as(e, test.id); });
      if (!stored) return stored.error();
      auto progress = tests.progress(test, session.user.id);
      if (!progress) return perception_error(progress.error());
      return private_json(201, {{"answer", answer_json(test, *stored)}, {"answered", progress->answered}, {"total", progress->total}});
    });
  }

  ApiResponse results(const auth::Session& session, const ApiRequest& req) {
    return with_answers(session, req, [](const pt::Test& test, const std::vector<pt::Answer>& answers) {
      return private_json(200, results_json(test, pt::results(test, answers)));
    });
  }

  ApiResponse results_csv(const auth::Session& session, const ApiRequest& req) {
    return with_answers(session, req, [](const pt::Test& test, const std::vector<pt::Answer>& answers) {
      return csv(pt::results_csv(test, pt::results(test, answers)), fmt::format("perception-test-{}-results.csv", test.id));
    });
  }

  ApiResponse answers_csv(const auth::Session& session, const ApiRequest& req) {
    return with_answers(session, req, [](const pt::Test& test, const std::vector<pt::Answer>& answers) {
      return csv(pt::answers_csv(test, answers), fmt::format("perception-test-{}-answers.csv", test.id));
    });
  }

 private:
  store::Database& db() { return s_.auth.db; }
  std::mutex& mutex() { return s_.auth.db_mutex; }

  static bool is_teacher(const auth::Session& s) { return s.user.role == auth::Role::teacher; }

  // A not_found of the store as the same 404 an unreachable test gets; other failures as they are.
  static ApiResponse not_found_as(const pt::PerceptionError& e, std::int64_t id) {
    return api::not_found_as(e, kWhat, id, perception_error);
  }

  // With the lock held: the test of the path's {id}, when may(test) says the session may reach it, else the
  // same 404 as for an id that does not exist.
  template <typename May>
  std::expected<pt::Test, ApiResponse> path_test(const ApiRequest& req, May&& may) {
    auto id = path_id(req, "id", kWhat);
    if (!id) return std::unexpected(id.error());
    auto test = pt::PerceptionTests(db()).test(*id);
    if (!test) return std::unexpected(not_found_as(test.error(), *id));
    if (!may(*test)) return std::unexpected(no_such(kWhat, *id));
    return std::move(*test);
  }

  // With the lock held: the test of the path when the session may configure it (an admin: any; a teacher: the
  // tests they created), else its 404.
  std::expected<pt::Test, ApiResponse> configured_test(const auth::Session& session, const ApiRequest& req) {
    return path_test(req, [&](const pt::Test& t) { return !is_teacher(session) || t.created_by == session.user.id; });
  }

  // Under the lock: body(test) for the configured test of the path, else its 404.
  template <typename Body>
  ApiResponse with_test(const auth::Session& session, const ApiRequest& req, Body&& body) {
    return with_found(
        mutex(), [&] { return configured_test(session, req); }, std::forward<Body>(body));
  }

  // Under the lock: body(test) for the test of the path when the session's user is one of its raters, else 404
  // (whoever created it: configuring a test is not taking it).
  template <typename Body>
  ApiResponse with_rated_test(const auth::Session& session, const ApiRequest& req, Body&& body) {
    const auto may = [&](const pt::Test& t) { return t.rater(session.user.id) != nullptr; };
    return with_found(
        mutex(), [&] { return path_test(req, may); }, std::forward<Body>(body));
  }

  // body(test, answers) for the configured test and its answers, read under the lock; body (the results) runs
  // after it.
  template <typename Body>
  ApiResponse with_answers(const auth::Session& session, const ApiRequest& req, Body&& body) {
    using Read = std::expected<std::pair<pt::Test, std::vector<pt::Answer>>, ApiResponse>;
    auto read = with_found(
        mutex(), [&] { return configured_test(session, req); },
        [&](const pt::Test& test) -> Read {
          auto answers = pt::PerceptionTests(db()).answers(test.id);
          if (!answers) return std::unexpected(perception_error(answers.error()));
          return std::pair{test, std::move(*answers)};
        });
    if (!read) return read.error();
    return body(read->first, read->second);
  }

  PerceptionServices s_;
};

}  // namespace

void add_perception_routes(http::Router& router, PerceptionServices services) {
  using H = PerceptionHandlers;
  // staff(method, pattern, summary, handler) adds a route for admins and teachers (who configure tests), rater(...)
  // one for whoever rates; answers name raters and their answers, so none is cached.
  const auto [staff, rater] = private_route_group<H>(router, services, authorize_staff, authorize_rater);
  staff("GET", "/api/v1/perception-tests", "List perception tests (an admin's: all; a teacher's: their own)", &H::list_tests);
  staff("POST", "/api/v1/perception-tests", "Configure a perception test", &H::create_test);
  staff("GET", "/api/v1/perception-tests/{id}", "One perception test with its raters' progress", &H::test);
  staff("DELETE", "/api/v1/perception-tests/{id}", "Delete a perception test and every answer", &H::delete_test);
  staff("GET", "/api/v1/perception-raters", "The users a perception test may name as raters", &H::raters);
  rater("GET", "/api/v1/me/perception-tests", "The perception tests the signed-in user rates", &H::my_tests);
  rater("GET", "/api/v1/perception-tests/{id}/next", "The caller's next unanswered trial", &H::next);
  rater("POST", "/api/v1/perception-tests/{id}/answers", "Answer one of the caller's trials", &H::answer);
  staff("GET", "/api/v1/perception-tests/{id}/results", "A perception test's results per item, condition and overall", &H::results);
  staff("GET", "/api/v1/perception-tests/{id}/results.csv", "A perception test's results as CSV", &H::results_csv);
  staff("GET", "/api/v1/perception-tests/{id}/answers.csv", "A perception test's answers as CSV", &H::answers_csv);
}

}  // namespace fayin::api
