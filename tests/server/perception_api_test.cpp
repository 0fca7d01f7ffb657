// Perception tests on a real `fayin serve` (api/perception_routes.cpp, docs/perception.md): a teacher configures
// a test, two raters take it (each in their own seeded order, resuming where they stopped after signing in
// again), answers cannot be changed by anyone, and the results and both CSV exports equal a hand computation
// from the answers given here; a test without answers says empty; every route for every kind of caller; bad
// bodies refused naming the field with nothing stored; the audit trail.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "ema/recording.hpp"
#include "server_process.hpp"
#include "store/default_speaker.hpp"
#include "store/recordings.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;

// A store with a speaker "lab" whose recording lab_001 says 知识 (word labels in Hanzi), made before the server
// starts on it, and removed after the server stops.
struct LabStore {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fayin_perception_api_" + std::to_string(::getpid()));
  std::filesystem::path db = dir / "fayin.db";
  LabStore() {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto store = store::open_store(db);
    if (!store) {
      ADD_FAILURE() << store.error().message;
      return;
    }
    auto speaker = store::default_speaker();
    if (!speaker) return;
    speaker->id = "lab";
    speaker->name = "Lab";
    speaker->provenance = synth::Provenance::recording;
    ema::Recording r;
    r.name = "lab_001";
    r.source = "lab_001.pos";
    r.sample_rate_hz = 100;
    r.present.fill(true);
    for (int f = 0; f < 10; ++f) r.position_mm.push_back(synth::Pose::Constant(1.0 + 0.1 * f));
    r.static_mm = synth::Pose::Constant(1.0);
    r.static_interval_s = {0.0, 0.02};
    r.phones = {{"sil", 0.0, 0.02}};
    r.words = {{"sil", 0.0, 0.02}, {"知", 0.02, 0.05}, {"识", 0.05, 0.09}};
    auto saved = store::save_imported_speaker(*store, *speaker, "mandarin", {r}, "perception api test");
    if (!saved) ADD_FAILURE() << saved.error().message;
  }
  ~LabStore() { std::filesystem::remove_all(dir); }
};

ServerProcess& server() {
  static LabStore store;
  static ServerProcess s({}, store.db);
  return s;
}

HttpResult call(const std::string& method, const std::string& target, const std::string& body = "", const std::string& cookie = "") {
  return http_request(server().port(), method, target, body, "application/json", cookie.empty() ? Headers{} : session_headers(cookie));
}

json body_of(const HttpResult& r) { return json::parse(r.body, nullptr, false); }

std::int64_t user_id(const std::string& cookie) {
  return body_of(call("GET", "/api/v1/session", "", cookie))["user"]["id"].get<std::int64_t>();
}

// A second sign-in of an existing staff user (another browser, or the same after a dropped connection).
std::string sign_in_again(const std::string& name) {
  const HttpResult in = call("POST", "/api/v1/session", json{{"name", name}, {"password", kTestPassword}}.dump());
  EXPECT_EQ(in.status, 201) << in.body;
  const std::string set = in.header("Set-Cookie");
  return set.substr(0, set.find(';'));
}

struct Clinic {
  std::string admin, teacher, other_teacher, rater_a, rater_b, outsider, child;
  std::int64_t teacher_id = 0, rater_a_id = 0, rater_b_id = 0, outsider_id = 0, admin_id = 0;
};

const Clinic& clinic() {
  static const Clinic c = [] {
    Clinic made;
    made.admin = sign_in_staff(server(), "admin", "pt.admin");
    made.teacher = sign_in_staff(server(), "teacher", "pt.teacher");
    made.other_teacher = sign_in_staff(server(), "teacher", "pt.other");
    made.rater_a = sign_in_staff(server(), "rater", "pt.rater.a");
    made.rater_b = sign_in_staff(server(), "rater", "pt.rater.b");
    made.outsider = sign_in_staff(server(), "rater", "pt.rater.c");
    made.admin_id = user_id(made.admin);
    made.teacher_id = user_id(made.teacher);
    made.rater_a_id = user_id(made.rater_a);
    made.rater_b_id = user_id(made.rater_b);
    made.outsider_id = user_id(made.outsider);
    // A child of the teacher, signed in on its device with a code.
    const json child = {
        {"pseudonym", "小红"}, {"birth_year", 2018}, {"hearing", "none"}, {"consent", {{"given_by", "parent"}, {"date", "2024-01-15"}}}};
    const HttpResult added = call("POST", "/api/v1/children", child.dump(), made.teacher);
    EXPECT_EQ(added.status, 201) << added.body;
    const std::string base = "/api/v1/children/" + std::to_string(body_of(added)["child"]["id"].get<std::int64_t>());
    const HttpResult code = call("POST", base + "/codes", "", made.teacher);
    const HttpResult in = call("POST", "/api/v1/session/child", json{{"code", body_of(code)["code"]}}.dump());
    EXPECT_EQ(in.status, 201) << in.body;
    made.child = in.header("Set-Cookie").substr(0, in.header("Set-Cookie").find(';'));
    return made;
  }();
  return c;
}

json pair_test_body(std::vector<std::int64_t> raters) {
  return {{"name", "zh/z and sh/s, front vs side"},
          {"kind", "discrimination"},
          {"items", {{{"a", "zhī"}, {"b", "zi1"}}, {{"a", "shi1"}, {"b", "sī"}}}},
          {"views", {"front", "side"}},
          {"models", {"cm"}},
          {"raters", raters}};
}

json rating_test_body(std::vector<std::int64_t> raters) {
  return {{"name", "Table 3"}, {"kind", "rating"},    {"items", {{{"text", "知识"}}, {{"text", "ma1"}}}},
          {"views", {"both"}}, {"models", {"paper"}}, {"speaker", "lab"},
          {"speed", 0.25},     {"repetitions", 2},    {"raters", raters}};
}

std::int64_t create(const json& body, const std::string& cookie) {
  const HttpResult r = call("POST", "/api/v1/perception-tests", body.dump(), cookie);
  EXPECT_EQ(r.status, 201) << r.body;
  const json j = body_of(r);
  if (!j.is_object() || !j.contains("test")) return 0;
  return j["test"]["id"].get<std::int64_t>();
}

std::string base(std::int64_t test) { return "/api/v1/perception-tests/" + std::to_string(test); }

class PerceptionApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server().started()) << server().output();
    ASSERT_FALSE(clinic().child.empty());
  }
};

// The hand computation -----------------------------------------------------------------------------------

double wilson_low(int k, int n) {
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, d = 1 + z * z / n;
  return std::max(0.0, ((p + z * z / (2 * n)) - z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n))) / d);
}
double wilson_high(int k, int n) {
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, d = 1 + z * z / n;
  return std::min(1.0, ((p + z * z / (2 * n)) + z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n))) / d);
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// What one rater's answer was, as the test gave it.
struct Given {
  std::int64_t rater = 0;
  int trial = 0;
  std::int64_t item = 0;
  std::string view, shown_first, first;
  bool correct = false;
  int response_ms = 0;
  int score = 0;
};

struct Tally {
  int n = 0, correct = 0;
  long long ms = 0;
  std::vector<int> scores;
  void add(const Given& g) {
    ++n;
    correct += g.correct ? 1 : 0;
    ms += g.response_ms;
    if (g.score) scores.push_back(g.score);
  }
};

void expect_pair_cell(const json& cell, const Tally& t, const std::string& what) {
  if (t.n == 0) {
    EXPECT_EQ(cell, (json{{"trials", 0}, {"empty", true}})) << what;
    return;
  }
  EXPECT_EQ(cell["trials"], t.n) << what;
  EXPECT_EQ(cell["correct"], t.correct) << what;
  EXPECT_NEAR(cell["rate"].get<double>(), static_cast<double>(t.correct) / t.n, 1e-12) << what;
  EXPECT_NEAR(cell["low"].get<double>(), wilson_low(t.correct, t.n), 1e-9) << what;
  EXPECT_NEAR(cell["high"].get<double>(), wilson_high(t.correct, t.n), 1e-9) << what;
  EXPECT_NEAR(cell["mean_response_ms"].get<double>(), static_cast<double>(t.ms) / t.n, 1e-9) << what;
  EXPECT_FALSE(cell.contains("empty")) << what;
}

std::string pair_csv_figures(const Tally& t) {
  if (t.n == 0) return "0,,,,,";
  return std::to_string(t.n) + "," + std::to_string(t.correct) + "," + fixed(static_cast<double>(t.correct) / t.n, 4) + "," +
         fixed(wilson_low(t.correct, t.n), 4) + "," + fixed(wilson_high(t.correct, t.n), 4) + "," +
         fixed(static_cast<double>(t.ms) / t.n, 1);
}

// A rater takes their trials through next and answers: the answer for trial index i is made by decide(i, trial).
// Returns what was given; stops after `count` answers.
std::vector<Given> take(std::int64_t test, const std::string& cookie, std::int64_t rater, int count,
                        const std::function<json(int, const json&)>& decide) {
  std::vector<Given> given;
  for (int n = 0; n < count; ++n) {
    const HttpResult next = call("GET", base(test) + "/next", "", cookie);
    EXPECT_EQ(next.status, 200) << next.body;
    const json j = body_of(next);
    if (j["done"].get<bool>()) break;
    const json trial = j["trial"];
    json answer = decide(n, trial);
    answer["trial"] = trial["index"];
    const HttpResult stored = call("POST", base(test) + "/answers", answer.dump(), cookie);
    EXPECT_EQ(stored.status, 201) << stored.body;
    const json a = body_of(stored)["answer"];
    EXPECT_EQ(body_of(stored)["answered"], j["answered"].get<int>() + 1);
    EXPECT_EQ(body_of(stored)["total"], j["total"]);
    Given g;
    g.rater = rater;
    g.trial = trial["index"].get<int>();
    g.item = trial["item"].get<std::int64_t>();
    g.view = trial["view"].get<std::string>();
    g.response_ms = answer["response_ms"].get<int>();
    if (trial["kind"] == "discrimination") {
      g.shown_first = trial["play"][0].get<std::string>();
      g.first = answer["first"].get<std::string>();
      g.correct = g.first == g.shown_first;
      EXPECT_EQ(a["first"], g.first);
      EXPECT_FALSE(a.contains("correct")) << "a rater gets no feedback on their answer: " << a;
      EXPECT_FALSE(a.contains("shown_first")) << a;
    } else {
      g.score = answer["score"].get<int>();
      EXPECT_EQ(a["score"], g.score);
    }
    given.push_back(g);
  }
  return given;
}

// The whole path ---------------------------------------------------------------------------------------------

TEST_F(PerceptionApiTest, TwoRatersTakeADiscriminationTestAndTheResultsAreTheHandComputation) {
  const Clinic& c = clinic();
  const HttpResult made = call("POST", "/api/v1/perception-tests", pair_test_body({c.rater_a_id, c.rater_b_id}).dump(), c.teacher);
  ASSERT_EQ(made.status, 201) << made.body;
  const json test = body_of(made)["test"];
  const std::int64_t id = test["id"].get<std::int64_t>();
  EXPECT_EQ(made.header("Location"), base(id));
  EXPECT_EQ(test["kind"], "discrimination");
  EXPECT_EQ(test["created_by"], c.teacher_id);
  EXPECT_EQ(test["speaker"], "default");
  EXPECT_EQ(test["speaker_estimated"], true);
  EXPECT_EQ(test["speed"], 0.5);
  EXPECT_EQ(test["trials_per_rater"], 4);
  ASSERT_EQ(test["items"].size(), 2u);
  EXPECT_EQ(test["items"][0]["a"], "zhi1") << "texts are stored tone-numbered";
  EXPECT_EQ(test["items"][1]["b"], "si1");
  ASSERT_EQ(test["raters"].size(), 2u);
  EXPECT_EQ(test["raters"][0], (json{{"id", c.rater_a_id}, {"name", "pt.rater.a"}, {"answered", 0}, {"total", 4}}));
  EXPECT_FALSE(test["raters"][0].contains("seed")) << "a rater's seed stays in the store";
  std::map<std::int64_t, std::pair<std::string, std::string>> items;
  for (const json& i : test["items"]) items[i["id"].get<std::int64_t>()] = {i["a"], i["b"]};

  // The raters see the test in their list.
  const json mine = body_of(call("GET", "/api/v1/me/perception-tests", "", c.rater_a));
  ASSERT_EQ(mine["tests"].size(), 1u);
  EXPECT_EQ(mine["tests"][0],
            (json{{"id", id}, {"name", "zh/z and sh/s, front vs side"}, {"kind", "discrimination"}, {"answered", 0}, {"total", 4}}));
  EXPECT_EQ(body_of(call("GET", "/api/v1/me/perception-tests", "", c.outsider))["tests"].size(), 0u);

  // A's first trial, then the same after signing in again: the sequence comes from the stored seed.
  const json first = body_of(call("GET", base(id) + "/next", "", c.rater_a));
  EXPECT_EQ(first["done"], false);
  EXPECT_EQ(first["answered"], 0);
  EXPECT_EQ(first["total"], 4);
  const json trial0 = first["trial"];
  EXPECT_EQ(trial0["index"], 0);
  EXPECT_EQ(trial0["model"], "cm");
  EXPECT_EQ(trial0["speaker"], "default");
  EXPECT_EQ(trial0["speed"], 0.5);
  const auto& pair0 = items.at(trial0["item"].get<std::int64_t>());
  EXPECT_EQ(trial0["texts"], (json{pair0.first, pair0.second}));
  EXPECT_TRUE(trial0["play"] == json({pair0.first, pair0.second}) || trial0["play"] == json({pair0.second, pair0.first})) << trial0;

  // A answers trials 0 and 1 (right, then wrong), "reconnects" and resumes at trial 2 with the same sequence.
  std::vector<Given> given = take(id, c.rater_a, c.rater_a_id, 2, [](int n, const json& t) {
    return json{{"first", t["play"][n % 2 == 0 ? 0 : 1]}, {"response_ms", 900 + 100 * n}, {"view", t["view"]}};
  });
  ASSERT_EQ(given.size(), 2u);
  const std::string a_again = sign_in_again("pt.rater.a");
  const json resumed = body_of(call("GET", base(id) + "/next", "", a_again));
  EXPECT_EQ(resumed["answered"], 2);
  EXPECT_EQ(resumed["trial"]["index"], 2);
  EXPECT_EQ(resumed, body_of(call("GET", base(id) + "/next", "", a_again))) << "asking again changes nothing";
  EXPECT_EQ(resumed, body_of(call("GET", base(id) + "/next", "", c.rater_a))) << "the same on the first session";
  for (const Given& g : take(id, a_again, c.rater_a_id, 10, [](int n, const json&t) {
         return json{{"first", t["play"][n % 2 == 0 ? 1 : 0]}, {"response_ms", 500 + 250 * n}};
       }))
    given.push_back(g);
  ASSERT_EQ(given.size(), 4u);
  EXPECT_EQ(body_of(call("GET", base(id) + "/next", "", c.rater_a)), (json{{"done", true}, {"answered", 4}, {"total", 4}}));

  // Every item x condition once in A's sequence.
  std::set<std::pair<std::int64_t, std::string>> cells;
  for (const Given& g : given) cells.emplace(g.item, g.view);
  EXPECT_EQ(cells.size(), 4u);

  // A's answers cannot be changed: not by A again, and B's trial 0 is B's own.
  const HttpResult again =
      call("POST", base(id) + "/answers", json{{"trial", 0}, {"first", given[0].shown_first}, {"response_ms", 1}}.dump(), c.rater_a);
  EXPECT_EQ(again.status, 409) << again.body;
  const std::string answers_before = call("GET", base(id) + "/answers.csv", "", c.teacher).body;
  // B answers three of four trials, all right but the last.
  for (const Given& g : take(id, c.rater_b, c.rater_b_id, 3, [](int n, const json&t) {
         return json{{"first", t["play"][n < 2 ? 0 : 1]}, {"response_ms", 1200 + 30 * n}};
       }))
    given.push_back(g);
  ASSERT_EQ(given.size(), 7u);
  const std::string answers_after = call("GET", base(id) + "/answers.csv", "", c.teacher).body;
  EXPECT_TRUE(answers_after.starts_with(answers_before)) << "A's rows (first: by rater, then trial) are as they were";
  EXPECT_GT(answers_after.size(), answers_before.size());
  EXPECT_EQ(call("POST", base(id) + "/answers", json{{"trial", 0}, {"first", "zhi1"}, {"response_ms", 1}}.dump(), c.outsider).status, 404);
  EXPECT_EQ(call("PUT", base(id) + "/answers", json{{"trial", 0}}.dump(), c.rater_a).status, 405) << "no route changes an answer";
  EXPECT_EQ(call("DELETE", base(id) + "/answers", "", c.teacher).status, 405);

  // The hand computation: per item x condition, per item, per condition, overall.
  std::map<std::pair<std::int64_t, std::string>, Tally> per_cell;
  std::map<std::int64_t, Tally> per_item;
  std::map<std::string, Tally> per_view;
  Tally overall;
  for (const Given& g : given) {
    per_cell[{g.item, g.view}].add(g);
    per_item[g.item].add(g);
    per_view[g.view].add(g);
    overall.add(g);
  }
  const HttpResult got = call("GET", base(id) + "/results", "", c.teacher);
  ASSERT_EQ(got.status, 200) << got.body;
  const json r = body_of(got);
  EXPECT_EQ(r["answered"], 7);
  EXPECT_EQ(r["expected"], 8);
  EXPECT_EQ(r["empty"], false);
  EXPECT_EQ(r["estimated_targets"], true);
  EXPECT_EQ(r["conditions"], json::parse(R"([{"view":"front","model":"cm"},{"view":"side","model":"cm"}])"));
  EXPECT_EQ(r["test"]["raters"][1]["answered"], 3);
  ASSERT_EQ(r["pairs"].size(), 2u);
  const std::array<std::string, 2> views = {"front", "side"};
  for (const json& pair : r["pairs"]) {
    const std::int64_t item = pair["item"].get<std::int64_t>();
    EXPECT_EQ(pair["a"], items.at(item).first);
    expect_pair_cell(pair["overall"], per_item[item], "item " + std::to_string(item));
    ASSERT_EQ(pair["by_condition"].size(), 2u);
    for (std::size_t k = 0; k < 2; ++k)
      expect_pair_cell(pair["by_condition"][k], per_cell[{item, views[k]}], "item " + std::to_string(item) + " " + views[k]);
  }
  for (std::size_t k = 0; k < 2; ++k) expect_pair_cell(r["by_condition"][k], per_view[views[k]], views[k]);
  expect_pair_cell(r["overall"], overall, "overall");
  // Each rater's rate over the whole test, by rater id.
  std::map<std::int64_t, Tally> per_rater;
  for (const Given& g : given) per_rater[g.rater].add(g);
  ASSERT_EQ(r["by_rater"].size(), 2u);
  for (const json& rr : r["by_rater"]) {
    const std::int64_t rater = rr["rater"].get<std::int64_t>();
    const Tally& t = per_rater[rater];
    EXPECT_EQ(rr["name"], rater == c.rater_a_id ? "pt.rater.a" : "pt.rater.b");
    EXPECT_EQ(rr["trials"], t.n);
    EXPECT_EQ(rr["correct"], t.correct);
    EXPECT_NEAR(rr["rate"].get<double>(), static_cast<double>(t.correct) / t.n, 1e-12);
  }
  EXPECT_EQ(r["by_rater"][0]["rater"], std::min(c.rater_a_id, c.rater_b_id));

  // results.csv, row by row from the same tallies.
  const HttpResult csv = call("GET", base(id) + "/results.csv", "", c.teacher);
  ASSERT_EQ(csv.status, 200) << csv.body;
  EXPECT_EQ(csv.content_type, "text/csv; charset=utf-8");
  EXPECT_EQ(csv.header("Content-Disposition"), "attachment; filename=\"perception-test-" + std::to_string(id) + "-results.csv\"");
  EXPECT_EQ(csv.header("Cache-Control"), "no-store");
  std::string expected = "item,a,b,view,model,trials,correct,rate,low,high,mean_response_ms,a_read,b_read,a_hanzi,b_hanzi\r\n";
  const std::vector<std::int64_t> order = {test["items"][0]["id"].get<std::int64_t>(), test["items"][1]["id"].get<std::int64_t>()};
  // Last on each row, the texts as a person reads them (tone marks), after the tone-numbered ones programs read, then
  // as typed in Hanzi: none here, typed in pinyin.
  const std::map<std::string, std::string> read = {{"zhi1", "zhī"}, {"zi1", "zī"}, {"shi1", "shī"}, {"si1", "sī"}};
  const auto read_of = [&](std::int64_t item) { return "," + read.at(items.at(item).first) + "," + read.at(items.at(item).second) + ",,"; };
  for (std::size_t i = 0; i < 2; ++i)
    for (const std::string& v : views)
      expected += std::to_string(i + 1) + "," + items.at(order[i]).first + "," + items.at(order[i]).second + "," + v + ",cm," +
                  pair_csv_figures(per_cell[{order[i], v}]) + read_of(order[i]) + "\r\n";
  for (std::size_t i = 0; i < 2; ++i)
    expected += std::to_string(i + 1) + "," + items.at(order[i]).first + "," + items.at(order[i]).second + ",all,," +
                pair_csv_figures(per_item[order[i]]) + read_of(order[i]) + "\r\n";
  for (const std::string& v : views) expected += "all,,," + v + ",cm," + pair_csv_figures(per_view[v]) + ",,,,\r\n";
  expected += "all,,,all,all," + pair_csv_figures(overall) + ",,,,\r\n";
  EXPECT_EQ(csv.body, expected);

  // answers.csv: one row per answer given, by rater and trial.
  std::vector<Given> sorted = given;
  std::sort(sorted.begin(), sorted.end(),
            [](const Given& x, const Given& y) { return std::tie(x.rater, x.trial) < std::tie(y.rater, y.trial); });
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < answers_after.size();) {
    const std::size_t end = answers_after.find("\r\n", at);
    lines.push_back(answers_after.substr(at, end - at));
    at = end + 2;
  }
  ASSERT_EQ(lines.size(), 1 + sorted.size());
  EXPECT_EQ(lines[0],
            "answer,rater,rater_name,trial,item,a,b,repetition,view,model,shown_first,first,correct,response_ms,answered_s,a_read,b_read,"
            "a_hanzi,b_hanzi");
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const Given& g = sorted[i];
    const std::size_t position = g.item == order[0] ? 1 : 2;
    const std::string name = g.rater == c.rater_a_id ? "pt.rater.a" : "pt.rater.b";
    const std::string tail = std::to_string(g.rater) + "," + name + "," + std::to_string(g.trial) + "," + std::to_string(position) + "," +
                             items.at(g.item).first + "," + items.at(g.item).second + ",1," + g.view + ",cm," + g.shown_first + "," +
                             g.first + "," + (g.correct ? "1" : "0") + "," + std::to_string(g.response_ms) + ",";
    EXPECT_NE(lines[i + 1].find("," + tail), std::string::npos) << lines[i + 1] << " should hold " << tail;
    EXPECT_TRUE(lines[i + 1].ends_with(read_of(g.item))) << lines[i + 1];
  }

  // The admin sees it too; the other teacher does not, and deleting it takes every answer.
  EXPECT_EQ(call("GET", base(id) + "/results", "", c.admin).status, 200);
  EXPECT_EQ(call("GET", base(id) + "/results", "", c.other_teacher).status, 404);
  ASSERT_EQ(call("DELETE", base(id), "", c.teacher).status, 204);
  EXPECT_EQ(call("GET", base(id), "", c.teacher).status, 404);
  EXPECT_EQ(call("GET", base(id) + "/next", "", c.rater_a).status, 404);
  EXPECT_EQ(body_of(call("GET", "/api/v1/me/perception-tests", "", c.rater_a))["tests"].size(), 0u);
}

TEST_F(PerceptionApiTest, ARatingTestUsesTheSpeakersRecordingAsReferenceAndSummarizesScores) {
  const Clinic& c = clinic();
  const std::int64_t id = create(rating_test_body({c.rater_a_id, c.rater_b_id}), c.admin);
  ASSERT_NE(id, 0);
  const json test = body_of(call("GET", base(id), "", c.admin))["test"];
  EXPECT_EQ(test["speaker_estimated"], false) << "lab's targets come from recordings";
  EXPECT_EQ(test["speed"], 0.25);
  ASSERT_EQ(test["items"].size(), 2u);
  EXPECT_EQ(test["items"][0]["reference"], (json{{"kind", "recording"}, {"recording", "lab_001"}}));
  EXPECT_EQ(test["items"][1]["reference"], (json{{"kind", "audio"}}));
  const std::string text0 = test["items"][0]["text"].get<std::string>();
  EXPECT_EQ(text0, "zhi1 shi5") << "知识 as the front end reads it, with its neutral tone";
  EXPECT_EQ(test["trials_per_rater"], 4);
  // Scores: A gives 5, 4, 3, 2 in sequence order, B 1, 5, 5, 4.
  const std::array<int, 4> a_scores = {5, 4, 3, 2}, b_scores = {1, 5, 5, 4};
  std::vector<Given> given = take(id, c.rater_a, c.rater_a_id, 4, [&](int n, const json& t) {
    EXPECT_EQ(t["kind"], "rating");
    EXPECT_TRUE(t.contains("text") && t.contains("reference") && !t.contains("play")) << t;
    return json{{"score", a_scores[static_cast<std::size_t>(n)]}, {"response_ms", 100 * (n + 1)}};
  });
  for (const Given& g : take(id, c.rater_b, c.rater_b_id, 4, [&](int n, const json&) {
         return json{{"score", b_scores[static_cast<std::size_t>(n)]}, {"response_ms", 50}};
       }))
    given.push_back(g);
  ASSERT_EQ(given.size(), 8u);
  const json r = body_of(call("GET", base(id) + "/results", "", c.admin));
  EXPECT_EQ(r["answered"], 8);
  EXPECT_EQ(r["estimated_targets"], false);
  ASSERT_EQ(r["texts"].size(), 2u);
  const auto summary = [](const std::vector<int>& s) {
    double mean = 0;
    for (int x : s) mean += x;
    mean /= static_cast<double>(s.size());
    double ss = 0;
    for (int x : s) ss += (x - mean) * (x - mean);
    std::array<int, 5> hist{};
    for (int x : s) ++hist[static_cast<std::size_t>(x - 1)];
    return std::tuple{mean, std::sqrt(ss / static_cast<double>(s.size() - 1)), hist};
  };
  std::vector<int> all;
  for (const json& t : r["texts"]) {
    std::vector<int> scores;
    for (const Given& g : given)
      if (g.item == t["item"].get<std::int64_t>()) scores.push_back(g.score);
    all.insert(all.end(), scores.begin(), scores.end());
    const auto [mean, sd, hist] = summary(scores);
    EXPECT_EQ(t["overall"]["count"], scores.size());
    EXPECT_NEAR(t["overall"]["mean"].get<double>(), mean, 1e-12);
    EXPECT_NEAR(t["overall"]["sd"].get<double>(), sd, 1e-12);
    EXPECT_EQ(t["overall"]["histogram"], json(hist));
    EXPECT_EQ(t["by_condition"][0], t["overall"]) << "one condition";
  }
  const auto [mean, sd, hist] = summary(all);
  EXPECT_NEAR(mean, 29.0 / 8, 1e-12) << "the scores given";
  EXPECT_NEAR(r["overall"]["mean"].get<double>(), mean, 1e-12);
  EXPECT_NEAR(r["overall"]["sd"].get<double>(), sd, 1e-12);
  EXPECT_EQ(r["overall"]["histogram"], json(hist));
  EXPECT_EQ(r["texts"][0]["reference"]["kind"], "recording");
  // A score off the scale, or a pair's answer, is refused.
  const std::int64_t other = create(rating_test_body({c.rater_a_id}), c.admin);
  for (const json& bad : {json{{"trial", 0}, {"score", 6}, {"response_ms", 1}}, json{{"trial", 0}, {"first", "ma1"}, {"response_ms", 1}}}) {
    const HttpResult refused = call("POST", base(other) + "/answers", bad.dump(), c.rater_a);
    EXPECT_EQ(refused.status, 422) << refused.body;
  }
}

// Texts typed in Hanzi (docs/perception.md): a pair typed 知道 / 资道 keeps them beside its tone-numbered texts, in the
// test, the rater's trials (what they are told) and the results; the CSVs read "知道 zhī dào" and carry the Hanzi in
// columns of their own, after the tone-numbered ones; a pair typed in pinyin, and a rating text, answer "".
TEST_F(PerceptionApiTest, TextsTypedInHanziAreKeptToldToTheRaterAndExported) {
  const Clinic& c = clinic();
  json body = pair_test_body({c.rater_a_id});
  body["items"] = {{{"a", "知道"}, {"b", " 资道 "}}, {{"a", "shi1"}, {"b", "sī"}}};
  body["views"] = {"front"};
  body["repetitions"] = 2;
  const std::int64_t id = create(body, c.teacher);
  ASSERT_NE(id, 0);
  const json test = body_of(call("GET", base(id), "", c.teacher))["test"];
  ASSERT_EQ(test["items"].size(), 2u);
  EXPECT_EQ(test["items"][0]["a"], "zhi1 dao4");
  EXPECT_EQ(test["items"][0]["b"], "zi1 dao4");
  EXPECT_EQ(test["items"][0]["a_hanzi"], "知道");
  EXPECT_EQ(test["items"][0]["b_hanzi"], "资道") << "as typed, without the blanks around it";
  EXPECT_EQ(test["items"][1]["a_hanzi"], "");
  EXPECT_EQ(test["items"][1]["b_hanzi"], "");
  // The same pair by its pinyin is the same pair.
  json twice = body;
  twice["items"] = {{{"a", "知道"}, {"b", "资道"}}, {{"a", "zi1 dao4"}, {"b", "zhi1 dao4"}}};
  const HttpResult refused = call("POST", "/api/v1/perception-tests", twice.dump(), c.teacher);
  EXPECT_EQ(refused.status, 422) << refused.body;
  EXPECT_EQ(body_of(refused)["detail"], "items[1]: the pair is given twice");

  // Each trial tells the rater the texts' Hanzi beside them, in the same order; the answer is by the pinyin.
  const std::vector<Given> given = take(id, c.rater_a, c.rater_a_id, 4, [](int, const json& trial) {
    const json typed = trial["texts"][0] == "zhi1 dao4" ? json::array({"知道", "资道"}) : json::array({"", ""});
    EXPECT_EQ(trial["texts_hanzi"], typed) << trial;
    return json{{"first", trial["play"][0]}, {"response_ms", 300}};
  });
  ASSERT_EQ(given.size(), 4u);
  const json results = body_of(call("GET", base(id) + "/results", "", c.teacher));
  ASSERT_EQ(results["pairs"].size(), 2u);
  EXPECT_EQ(results["pairs"][0]["a_hanzi"], "知道");
  EXPECT_EQ(results["pairs"][0]["b_hanzi"], "资道");

  const std::string csv = call("GET", base(id) + "/results.csv", "", c.teacher).body;
  EXPECT_EQ(csv.substr(0, csv.find("\r\n")),
            "item,a,b,view,model,trials,correct,rate,low,high,mean_response_ms,a_read,b_read,a_hanzi,b_hanzi");
  EXPECT_NE(csv.find("\r\n1,zhi1 dao4,zi1 dao4,front,cm,2,2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",300.0,知道 zhī dào,资道 zī dào,知道,资道\r\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",300.0,shī,sī,,\r\n"), std::string::npos) << csv;
  const std::string answers = call("GET", base(id) + "/answers.csv", "", c.teacher).body;
  std::size_t typed_rows = 0;
  for (std::size_t at = answers.find("知道 zhī dào,资道 zī dào,知道,资道\r\n"); at != std::string::npos;
       at = answers.find("知道 zhī dào,资道 zī dào,知道,资道\r\n", at + 1))
    ++typed_rows;
  EXPECT_EQ(typed_rows, 2u) << "one per answer to the pair typed in Hanzi: " << answers;

  // A rating text typed in Hanzi likewise: hanzi in the test and the trial, text_hanzi last in the CSVs.
  const std::int64_t rating = create(rating_test_body({c.rater_a_id}), c.teacher);
  const json rated = body_of(call("GET", base(rating), "", c.teacher))["test"];
  EXPECT_EQ(rated["items"][0]["hanzi"], "知识");
  EXPECT_EQ(rated["items"][1]["hanzi"], "");
  const json next = body_of(call("GET", base(rating) + "/next", "", c.rater_a))["trial"];
  EXPECT_EQ(next["hanzi"], next["text"] == "zhi1 shi5" ? "知识" : "") << next;
  const std::string rating_csv = call("GET", base(rating) + "/results.csv", "", c.teacher).body;
  EXPECT_NE(rating_csv.find(",知识 zhī shi,知识\r\n"), std::string::npos) << rating_csv;
  EXPECT_NE(rating_csv.find(",text_read,text_hanzi\r\n"), std::string::npos) << rating_csv;
}

TEST_F(PerceptionApiTest, ATestWithoutAnswersSaysEmptyNotZero) {
  const Clinic& c = clinic();
  const std::int64_t id = create(pair_test_body({c.rater_a_id}), c.teacher);
  const json r = body_of(call("GET", base(id) + "/results", "", c.teacher));
  EXPECT_EQ(r["empty"], true);
  EXPECT_EQ(r["answered"], 0);
  EXPECT_EQ(r["expected"], 4);
  const json empty = {{"trials", 0}, {"empty", true}};
  EXPECT_EQ(r["overall"], empty);
  for (const json& pair : r["pairs"]) {
    EXPECT_EQ(pair["overall"], empty);
    for (const json& cell : pair["by_condition"]) EXPECT_EQ(cell, empty);
  }
  const std::string csv = call("GET", base(id) + "/results.csv", "", c.teacher).body;
  EXPECT_EQ(csv.find("0.0000"), std::string::npos) << "no zeros for no data: " << csv;
  EXPECT_NE(csv.find("all,,,all,all,0,,,,,,,,,\r\n"), std::string::npos) << csv;
  EXPECT_EQ(call("GET", base(id) + "/answers.csv", "", c.teacher).body,
            "answer,rater,rater_name,trial,item,a,b,repetition,view,model,shown_first,first,correct,response_ms,answered_s,a_read,b_read,"
            "a_hanzi,b_hanzi\r\n");
  const json rating = body_of(call("GET", base(create(rating_test_body({c.rater_a_id}), c.teacher)) + "/results", "", c.teacher));
  EXPECT_EQ(rating["empty"], true);
  EXPECT_EQ(rating["overall"], (json{{"count", 0}, {"empty", true}}));
}

// Every route x every caller ---------------------------------------------------------------------------------

enum Caller { kAdmin, kCreator, kOtherTeacher, kRaterOn, kRaterOff, kChild, kSignedOut, kCallers };
constexpr std::array<const char*, kCallers> kCallerNames = {"admin",           "creator teacher", "other teacher", "rater on the test",
                                                            "rater not on it", "child",           "signed out"};

TEST_F(PerceptionApiTest, EveryRouteAnswersEveryCallerAsTheTableSays) {
  const Clinic& c = clinic();
  const std::array<std::string, kCallers> cookies = {c.admin, c.teacher, c.other_teacher, c.rater_a, c.outsider, c.child, ""};
  struct RouteCase {
    std::string method, path, body;
    std::array<int, kCallers> expect;
    bool fresh;  // a new test for each caller (the route changes it for good)
  };
  const std::string create_body = pair_test_body({c.rater_a_id}).dump();
  // admin, creator, other teacher, rater on, rater off, child, signed out
  constexpr std::array<int, kCallers> kConfig = {200, 200, 404, 403, 403, 403, 401};
  constexpr std::array<int, kCallers> kRater = {404, 404, 404, 200, 404, 403, 401};
  const std::vector<RouteCase> cases = {
      {"GET", "/api/v1/perception-tests", "", {200, 200, 200, 403, 403, 403, 401}, false},
      {"POST", "/api/v1/perception-tests", create_body, {201, 201, 201, 403, 403, 403, 401}, false},
      {"GET", "/api/v1/perception-tests/{id}", "", kConfig, false},
      {"DELETE", "/api/v1/perception-tests/{id}", "", {204, 204, 404, 403, 403, 403, 401}, true},
      {"GET", "/api/v1/me/perception-tests", "", {200, 200, 200, 200, 200, 403, 401}, false},
      {"GET", "/api/v1/perception-raters", "", {200, 200, 200, 403, 403, 403, 401}, false},
      {"GET", "/api/v1/perception-tests/{id}/next", "", kRater, false},
      {"POST",
       "/api/v1/perception-tests/{id}/answers",
       R"({"trial":0,"first":"{first}","response_ms":700})",
       {404, 404, 404, 201, 404, 403, 401},
       true},
      {"GET", "/api/v1/perception-tests/{id}/results", "", kConfig, false},
      {"GET", "/api/v1/perception-tests/{id}/results.csv", "", kConfig, false},
      {"GET", "/api/v1/perception-tests/{id}/answers.csv", "", kConfig, false},
  };
  const std::int64_t shared = create(pair_test_body({c.rater_a_id}), c.teacher);
  std::set<std::pair<std::string, std::string>> covered;
  for (const RouteCase& route : cases) {
    covered.emplace(route.method, route.path);
    for (int caller = 0; caller < kCallers; ++caller) {
      const std::int64_t id = route.fresh ? create(pair_test_body({c.rater_a_id}), c.teacher) : shared;
      std::string path = route.path;
      if (const auto at = path.find("{id}"); at != std::string::npos) path.replace(at, 4, std::to_string(id));
      std::string body = route.body;
      if (const auto at = body.find("{first}"); at != std::string::npos)  // what rater A's trial 0 plays first
        body.replace(at, 7, body_of(call("GET", base(id) + "/next", "", c.rater_a))["trial"]["play"][0].get<std::string>());
      const HttpResult r = call(route.method, path, body, cookies[static_cast<std::size_t>(caller)]);
      EXPECT_EQ(r.status, route.expect[static_cast<std::size_t>(caller)])
          << route.method << " " << route.path << " by " << kCallerNames[static_cast<std::size_t>(caller)] << ": " << r.body.substr(0, 300);
      EXPECT_EQ(r.header("Cache-Control"), "no-store")
          << route.method << " " << route.path << " by " << kCallerNames[static_cast<std::size_t>(caller)];
    }
  }
  // Every perception route of the OpenAPI document is in the table.
  const json doc = body_of(call("GET", "/api/v1/openapi.json"));
  for (const auto& [path, methods] : doc["paths"].items()) {
    if (path.find("perception-") == std::string::npos) continue;
    for (const auto& [method, op] : methods.items()) {
      std::string upper = method;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      EXPECT_TRUE(covered.contains({upper, path})) << upper << " " << path << " is documented but not in the table";
    }
  }
  // Another teacher's test and a missing one get the very same answer; ids that are not ids name nothing.
  const HttpResult other = call("GET", base(shared), "", c.other_teacher);
  const HttpResult missing = call("GET", base(99999999), "", c.other_teacher);
  EXPECT_EQ(body_of(other)["error"], body_of(missing)["error"]);
  for (const char* path : {"/api/v1/perception-tests/abc", "/api/v1/perception-tests/0", "/api/v1/perception-tests/-1",
                           "/api/v1/perception-tests/1e3/results"})
    EXPECT_EQ(call("GET", path, "", c.admin).status, 404) << path;
  // The teacher lists their own tests, the other teacher none of them.
  const json listed = body_of(call("GET", "/api/v1/perception-tests", "", c.other_teacher))["tests"];
  for (const json& t : listed) EXPECT_NE(t["created_by"], c.teacher_id);
}

// Raters by name, and answers racing ---------------------------------------------------------------------------

TEST_F(PerceptionApiTest, ATeacherListsTheUsersWhoMayRateByName) {
  const Clinic& c = clinic();
  const std::string off = sign_in_staff(server(), "rater", "pt.rater.off");
  const std::int64_t off_id = user_id(off);
  ASSERT_EQ(call("PATCH", "/api/v1/users/" + std::to_string(off_id), json{{"disabled", true}}.dump(), c.admin).status, 200);
  const HttpResult r = call("GET", "/api/v1/perception-raters", "", c.teacher);
  ASSERT_EQ(r.status, 200) << r.body;
  const json raters = body_of(r)["raters"];
  std::map<std::int64_t, json> listed;
  std::vector<std::string> names;
  for (const json& u : raters) {
    EXPECT_EQ(u.size(), 3u) << "id, name and role only: " << u;
    listed[u["id"].get<std::int64_t>()] = u;
    names.push_back(u["name"].get<std::string>());
  }
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end())) << "by name";
  EXPECT_EQ(listed[c.rater_a_id], (json{{"id", c.rater_a_id}, {"name", "pt.rater.a"}, {"role", "rater"}}));
  EXPECT_EQ(listed[c.teacher_id]["role"], "teacher");
  EXPECT_EQ(listed[c.admin_id]["role"], "admin");
  EXPECT_FALSE(listed.contains(off_id)) << "a disabled user is no candidate";
  for (const auto& [id, u] : listed) EXPECT_NE(u["role"], "child");
  // Whoever is listed can be named: a test of every listed user is taken.
  std::vector<std::int64_t> everyone;
  for (const auto& [id, u] : listed) everyone.push_back(id);
  EXPECT_NE(create(pair_test_body(everyone), c.teacher), 0);
}

TEST_F(PerceptionApiTest, TwoAnswersToOneTrialAtOnceStoreOne) {
  const Clinic& c = clinic();
  const std::int64_t id = create(pair_test_body({c.rater_a_id}), c.teacher);
  const json trial = body_of(call("GET", base(id) + "/next", "", c.rater_a))["trial"];
  const std::string body = json{{"trial", trial["index"]}, {"first", trial["play"][0]}, {"response_ms", 10}}.dump();
  std::array<int, 2> status{};
  {
    std::vector<std::thread> racers;
    for (std::size_t i = 0; i < status.size(); ++i)
      racers.emplace_back([&, i] { status[i] = call("POST", base(id) + "/answers", body, c.rater_a).status; });
    for (std::thread& t : racers) t.join();
  }
  std::sort(status.begin(), status.end());
  EXPECT_EQ(status, (std::array<int, 2>{201, 409}));
  const std::string csv = call("GET", base(id) + "/answers.csv", "", c.teacher).body;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << "the header and one answer: " << csv;
}

// Bad bodies -------------------------------------------------------------------------------------------------

TEST_F(PerceptionApiTest, BadBodiesAreRefusedNamingTheFieldAndStoreNothing) {
  const Clinic& c = clinic();
  const auto tests = [&] { return call("GET", "/api/v1/perception-tests", "", c.admin).body; };
  const auto with = [&](const std::function<void(json&)>& change) {
    json b = pair_test_body({c.rater_a_id});
    change(b);
    return b.dump();
  };
  struct Bad {
    std::string body;
    int status;
    std::string names;
  };
  const auto refused = [&](const std::string& path, const std::string& cookie, const std::vector<Bad>& cases,
                           const std::function<std::string()>& state) {
    for (const Bad& b : cases) {
      const std::string before = state();
      const HttpResult r = call("POST", path, b.body, cookie);
      EXPECT_EQ(r.status, b.status) << b.body << " -> " << r.body;
      const json j = body_of(r);
      ASSERT_TRUE(j.is_object() && j.contains("detail")) << r.body;
      EXPECT_NE(j["detail"].get<std::string>().find(b.names), std::string::npos)
          << b.body << ": the detail should name '" << b.names << "': " << r.body;
      EXPECT_EQ(state(), before) << b.body << " changed what is stored";
    }
  };
  refused("/api/v1/perception-tests", c.teacher,
          {{"[]", 422, "body"},
           {"{\"name\":", 400, ""},
           {with([](json& b) { b["extra"] = 1; }), 422, "unknown field 'extra'"},
           {with([](json& b) { b.erase("name"); }), 422, "name"},
           {with([](json& b) { b["name"] = ""; }), 422, "name"},
           {with([](json& b) { b["name"] = 5; }), 422, "name"},
           {with([](json& b) { b["kind"] = "ranking"; }), 422, "kind"},
           {with([](json& b) { b["items"] = json::array(); }), 422, "items"},
           {with([](json& b) { b["items"] = "zhi1"; }), 422, "items"},
           {with([](json& b) {
              b["items"][1] = {{"a", "shi1"}};
            }),
            422, "items[1].b"},
           {with([](json& b) {
              b["items"][1] = {{"text", "shi1"}};
            }),
            422, "items[1]: unknown field 'text'"},
           {with([](json& b) { b["items"][0]["a"] = "zhx1"; }), 422, "items[0].a"},
           {with([](json& b) { b["items"][0]["b"] = "zhi1"; }), 422, "items[0].b"},
           {with([](json& b) { b["views"] = json::array(); }), 422, "views"},
           {with([](json& b) { b["views"] = {"top"}; }), 422, "views[0]"},
           {with([](json& b) {
              b["views"] = {"front", "front"};
            }),
            422, "views[1]"},
           {with([](json& b) { b["models"] = {"magic"}; }), 422, "models[0]"},
           {with([](json& b) {
              b["models"] = {"cm", "fitted"};
            }),
            422, "models: 'fitted' clips cannot be made"},
           {with([](json& b) { b["speaker"] = "nobody"; }), 422, "speaker"},
           {with([](json& b) { b["speed"] = 9; }), 422, "speed"},
           {with([](json& b) { b["speed"] = "fast"; }), 422, "speed"},
           {with([](json& b) { b["repetitions"] = 0; }), 422, "repetitions"},
           {with([](json& b) { b["repetitions"] = 1.5; }), 422, "repetitions"},
           {with([](json& b) { b["raters"] = json::array(); }), 422, "raters"},
           {with([&](json& b) {
              b["raters"] = {c.rater_a_id, c.rater_a_id};
            }),
            422, "raters[1]"},
           {with([](json& b) { b["raters"] = {"x"}; }), 422, "raters[0]"},
           {with([](json& b) { b["raters"] = {99999999}; }), 422, "raters[0]"}},
          tests);
  // Answers: bad bodies store nothing, not even for the right rater.
  const std::int64_t id = create(pair_test_body({c.rater_a_id}), c.teacher);
  const json trial = body_of(call("GET", base(id) + "/next", "", c.rater_a))["trial"];
  const std::string shown = trial["play"][0].get<std::string>();
  const std::string other_view = trial["view"] == "front" ? "side" : "front";
  const auto answers = [&] { return call("GET", base(id) + "/answers.csv", "", c.teacher).body; };
  refused(base(id) + "/answers", c.rater_a,
          {{"[]", 422, "body"},
           {json{{"first", shown}, {"response_ms", 1}}.dump(), 422, "trial"},
           {json{{"trial", "0"}, {"first", shown}, {"response_ms", 1}}.dump(), 422, "trial"},
           {json{{"trial", 4}, {"first", shown}, {"response_ms", 1}}.dump(), 422, "trial: 4 is not 0-3"},
           {json{{"trial", 0}, {"first", shown}}.dump(), 422, "response_ms"},
           {json{{"trial", 0}, {"first", shown}, {"response_ms", -5}}.dump(), 422, "response_ms"},
           {json{{"trial", 0}, {"response_ms", 1}}.dump(), 422, "first"},
           {json{{"trial", 0}, {"first", "ma1"}, {"response_ms", 1}}.dump(), 422, "first"},
           {json{{"trial", 0}, {"first", shown}, {"score", 3}, {"response_ms", 1}}.dump(), 422, "score"},
           {json{{"trial", 0}, {"first", shown}, {"response_ms", 1}, {"view", other_view}}.dump(), 422, "view"},
           {json{{"trial", 0}, {"first", shown}, {"response_ms", 1}, {"view", "top"}}.dump(), 422, "view"},
           {json{{"trial", 0}, {"first", shown}, {"response_ms", 1}, {"correct", true}}.dump(), 422, "unknown field 'correct'"}},
          answers);
  EXPECT_EQ(call("POST", base(id) + "/answers", json{{"trial", 0}, {"first", shown}, {"response_ms", 1}}.dump(), c.rater_a).status, 201);
}

// Audit ------------------------------------------------------------------------------------------------------

TEST_F(PerceptionApiTest, CreationAnswersAndDeletionAreAuditedByIdOnly) {
  const Clinic& c = clinic();
  const std::int64_t id = create(pair_test_body({c.rater_a_id}), c.teacher);
  const json trial = body_of(call("GET", base(id) + "/next", "", c.rater_a))["trial"];
  const HttpResult answered = call("POST", base(id) + "/answers",
                                   json{{"trial", trial["index"]}, {"first", trial["play"][1]}, {"response_ms", 3}}.dump(), c.rater_a);
  ASSERT_EQ(answered.status, 201) << answered.body;
  const std::int64_t answer = body_of(answered)["answer"]["id"].get<std::int64_t>();
  ASSERT_EQ(call("DELETE", base(id), "", c.admin).status, 204);
  const HttpResult log = call("GET", "/api/v1/audit?limit=200", "", c.admin);
  ASSERT_EQ(log.status, 200) << log.body;
  std::set<std::tuple<std::string, std::string, std::int64_t, std::int64_t>> seen;
  const json entries = body_of(log)["entries"];
  for (const json& e : entries)
    seen.emplace(e["action"].get<std::string>(), e["object_kind"].get<std::string>(), e["object_id"].get<std::int64_t>(),
                 e["actor_user_id"].get<std::int64_t>());
  EXPECT_TRUE(seen.contains({"create", "perception_test", id, c.teacher_id}));
  EXPECT_TRUE(seen.contains({"answer", "perception_answer", answer, c.rater_a_id}));
  EXPECT_TRUE(seen.contains({"delete", "perception_test", id, c.admin_id}));
  EXPECT_EQ(log.body.find("zhi1"), std::string::npos) << "ids only, never texts";
}

}  // namespace
}  // namespace fayin::testing
