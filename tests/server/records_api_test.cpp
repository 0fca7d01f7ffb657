// Children, error records, audio, analysis, drills and assignments on a real `fayin serve`
// (api/records_routes.cpp, docs/records.md): every route for every kind of caller, every bad body refused with
// nothing stored, the audit trail (ids, never content), complete erasure, the §2 analysis of hand-made records,
// the proposed drill, a child playing its assignment, and the retention purge of old audio.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "server_process.hpp"
#include "shared_server_calls.hpp"
#include "store/database.hpp"
#include "support/run_command.hpp"
#include "support/test_bytes.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;

ServerProcess& server() { return shared_server(); }

std::string today_utc(int offset_days = 0) {
  const std::time_t t = std::time(nullptr) + offset_days * 86400;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

std::int64_t id_of(const HttpResult& r, const char* key) {
  const json j = body_of(r);
  if (!j.is_object() || !j.contains(key) || !(*j.find(key)).contains("id")) {
    ADD_FAILURE() << key << ": " << r.status << " " << r.body.substr(0, 300);
    return 0;
  }
  return j[key]["id"].get<std::int64_t>();
}

// The staff of the clinic and one child signed in on its device; made once for the process.
struct Clinic : StaffSessions {
  explicit Clinic(StaffSessions staff) : StaffSessions(std::move(staff)) {}
  std::int64_t teacher_id = 0, other_teacher_id = 0, rater_id = 0;
};

std::int64_t user_id(const std::string& cookie) {
  return body_of(call("GET", "/api/v1/session", "", cookie))["user"]["id"].get<std::int64_t>();
}

const Clinic& clinic() {
  static const Clinic c = [] {
    Clinic made(sign_in_staff_of(server(), "rec"));
    made.teacher_id = user_id(made.teacher);
    made.other_teacher_id = user_id(made.other_teacher);
    made.rater_id = user_id(made.rater);
    return made;
  }();
  return c;
}

json new_child_body(const std::string& pseudonym = "小明") {
  return {{"pseudonym", pseudonym},
          {"birth_year", 2018},
          {"hearing", "cochlear_implant"},
          {"notes", "right ear CI since 2020"},
          {"consent", {{"given_by", "parent"}, {"date", "2024-01-15"}}}};
}

// One child of a teacher with a record (and its audio), an assigned drill and a drill not assigned.
struct World {
  std::int64_t child = 0, record = 0, drill = 0, free_drill = 0, assignment = 0, attempt = 0;
  std::string base() const { return "/api/v1/children/" + std::to_string(child); }
};

World make_world(const std::string& teacher, const std::string& pseudonym = "小明") {
  World w;
  w.child = id_of(call("POST", "/api/v1/children", new_child_body(pseudonym).dump(), teacher), "child");
  w.record = id_of(call("POST", w.base() + "/records", R"({"target":"zhi1","produced":"zi1","date":"2024-03-04"})", teacher), "record");
  EXPECT_EQ(call("PUT", w.base() + "/records/" + std::to_string(w.record) + "/audio", pcm16_wav(800), teacher, "audio/wav").status, 200);
  const std::string drill = R"({"name":"zh and z","items":[{"text":"zhi1","pair_with":"zi1","repetitions":3},{"text":"shi4"}]})";
  w.drill = id_of(call("POST", "/api/v1/drills", drill, teacher), "drill");
  w.free_drill = id_of(call("POST", "/api/v1/drills", drill, teacher), "drill");
  w.assignment =
      id_of(call("POST", w.base() + "/assignments", json{{"drill_id", w.drill}, {"due_date", "2099-12-31"}}.dump(), teacher), "assignment");
  return w;
}

// A child code from the codes route, redeemed on the child's "device": the session cookie.
std::string child_signs_in(const World& w, const std::string& teacher) {
  const HttpResult code = call("POST", w.base() + "/codes", "", teacher);
  EXPECT_EQ(code.status, 201) << code.body;
  const HttpResult in = call("POST", "/api/v1/session/child", json{{"code", body_of(code)["code"]}}.dump());
  EXPECT_EQ(in.status, 201) << in.body;
  const std::string set = in.header("Set-Cookie");
  return set.substr(0, set.find(';'));
}

// The world with a spoken attempt of its child at the assignment's first item, uploaded from the child's device.
World with_attempt(World w, const std::string& teacher) {
  const HttpResult r = call("POST", "/api/v1/me/assignments/" + std::to_string(w.assignment) + "/attempts?item=0", pcm16_wav(8000),
                            child_signs_in(w, teacher), "audio/wav");
  w.attempt = id_of(r, "attempt");
  return w;
}

std::string export_of(const World& w) {
  const HttpResult r = call("GET", w.base() + "/export", "", clinic().admin);
  EXPECT_EQ(r.status, 200) << r.body;
  return r.body;
}

class RecordsApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server().started()) << server().output();
    ASSERT_FALSE(clinic().rater.empty());
  }
};

// Every route x every caller ---------------------------------------------------------------------------------

enum Caller { kAdmin, kOwnTeacher, kOtherTeacher, kRater, kChild, kSignedOut, kCallers };
constexpr std::array<const char*, kCallers> kCallerNames = {"admin", "own teacher", "other teacher", "rater", "child", "signed out"};

struct RouteCase {
  std::string method;
  std::string path;  // {child} {record} {assignment} {drill} {free_drill} are replaced from the world
  std::string body;
  std::string content_type;
  std::array<int, kCallers> expect;
  bool fresh;  // changes the world for good: a new world for each caller
};

std::string fill(std::string path, const World& w) {
  const std::map<std::string, std::int64_t> values = {{"{child}", w.child},           {"{record}", w.record},
                                                      {"{drill}", w.drill},           {"{free_drill}", w.free_drill},
                                                      {"{assignment}", w.assignment}, {"{attempt}", w.attempt}};
  for (const auto& [key, value] : values)
    for (auto at = path.find(key); at != std::string::npos; at = path.find(key)) path.replace(at, key.size(), std::to_string(value));
  return path;
}

TEST_F(RecordsApiTest, EveryRouteAnswersEveryCallerAsTheTableSays) {
  const Clinic& c = clinic();
  const World base = with_attempt(make_world(c.teacher), c.teacher);
  const std::string child = child_signs_in(base, c.teacher);
  ASSERT_FALSE(child.empty());
  const std::array<std::string, kCallers> cookies = {c.admin, c.teacher, c.other_teacher, c.rater, child, ""};
  const std::string json_type = "application/json";
  const std::string new_child = new_child_body().dump();
  const std::string drill = R"({"name":"d","items":[{"text":"zhi1"}]})";
  const std::string assignment = R"({"drill_id":{drill},"due_date":"2099-12-31"})";
  // admin, own teacher, other teacher, rater, child, signed out
  constexpr std::array<int, kCallers> kChildRead = {200, 200, 404, 403, 403, 401};
  const std::vector<RouteCase> cases = {
      {"GET", "/api/v1/children", "", json_type, {200, 200, 200, 403, 403, 401}, false},
      {"POST", "/api/v1/children", new_child, json_type, {201, 201, 201, 403, 403, 401}, false},
      {"GET", "/api/v1/children/{child}", "", json_type, kChildRead, false},
      {"PATCH", "/api/v1/children/{child}", R"({"notes":"changed"})", json_type, kChildRead, false},
      {"DELETE", "/api/v1/children/{child}", "", json_type, {204, 204, 404, 403, 403, 401}, true},
      {"GET", "/api/v1/children/{child}/export", "", json_type, kChildRead, false},
      {"POST", "/api/v1/children/{child}/codes", "", json_type, {201, 201, 404, 403, 403, 401}, false},
      {"DELETE", "/api/v1/children/{child}/codes", "", json_type, kChildRead, true},
      {"GET", "/api/v1/children/{child}/records", "", json_type, kChildRead, false},
      {"POST",
       "/api/v1/children/{child}/records",
       R"({"target":"chi1","produced":"ci1"})",
       json_type,
       {201, 201, 404, 403, 403, 401},
       false},
      {"GET", "/api/v1/children/{child}/records/{record}", "", json_type, kChildRead, false},
      {"DELETE", "/api/v1/children/{child}/records/{record}", "", json_type, {204, 204, 404, 403, 403, 401}, true},
      {"PUT", "/api/v1/children/{child}/records/{record}/audio", pcm16_wav(400), "audio/wav", kChildRead, false},
      {"GET", "/api/v1/children/{child}/records/{record}/audio", "", json_type, kChildRead, false},
      {"GET", "/api/v1/children/{child}/attempts", "", json_type, kChildRead, false},
      {"GET", "/api/v1/children/{child}/attempts/{attempt}/audio", "", json_type, kChildRead, false},
      {"DELETE", "/api/v1/children/{child}/attempts/{attempt}", "", json_type, {204, 204, 404, 403, 403, 401}, true},
      {"POST",
       "/api/v1/children/{child}/attempts/{attempt}/record",
       R"({"produced":"zi1"})",
       json_type,
       {201, 201, 404, 403, 403, 401},
       true},
      {"GET", "/api/v1/children/{child}/analysis", "", json_type, kChildRead, false},
      {"GET", "/api/v1/analysis", "", json_type, {200, 200, 200, 403, 403, 401}, false},
      {"GET", "/api/v1/analysis?children={child}", "", json_type, kChildRead, false},
      {"GET", "/api/v1/children/{child}/proposed-drill", "", json_type, kChildRead, false},
      {"GET", "/api/v1/children/{child}/assignments", "", json_type, kChildRead, false},
      {"POST", "/api/v1/children/{child}/assignments", assignment, json_type, {201, 201, 404, 403, 403, 401}, false},
      {"DELETE", "/api/v1/children/{child}/assignments/{assignment}", "", json_type, {204, 204, 404, 403, 403, 401}, true},
      {"GET", "/api/v1/children/{child}/progress", "", json_type, kChildRead, false},
      {"GET", "/api/v1/children/{child}/report.html", "", json_type, kChildRead, false},
      {"GET", "/api/v1/drills", "", json_type, {200, 200, 200, 403, 403, 401}, false},
      {"POST", "/api/v1/drills", drill, json_type, {201, 201, 201, 403, 403, 401}, false},
      {"GET", "/api/v1/drills/{drill}", "", json_type, kChildRead, false},
      {"PUT", "/api/v1/drills/{drill}", drill, json_type, kChildRead, false},
      {"DELETE", "/api/v1/drills/{free_drill}", "", json_type, {204, 204, 404, 403, 403, 401}, true},
      {"GET", "/api/v1/me/assignments", "", json_type, {403, 403, 403, 403, 200, 401}, false},
      {"POST",
       "/api/v1/me/assignments/{assignment}/plays",
       R"({"event":"play","item":0})",
       json_type,
       {403, 403, 403, 403, 201, 401},
       false},
      {"POST", "/api/v1/me/assignments/{assignment}/attempts?item=0", pcm16_wav(4000), "audio/wav", {403, 403, 403, 403, 201, 401}, false},
      {"GET", "/api/v1/me/attempts/{attempt}/audio", "", json_type, {403, 403, 403, 403, 200, 401}, false},
      // Last: the child's own device takes the shared world's attempt back (the routes above have used it).
      {"DELETE", "/api/v1/me/attempts/{attempt}", "", json_type, {403, 403, 403, 403, 204, 401}, false},
  };
  std::set<std::pair<std::string, std::string>> covered;
  for (const RouteCase& route : cases) {
    covered.emplace(route.method, route.path.substr(0, route.path.find('?')));
    for (int caller = 0; caller < kCallers; ++caller) {
      const bool spoken = route.path.find("{attempt}") != std::string::npos;
      const World w = !route.fresh ? base : spoken ? with_attempt(make_world(c.teacher), c.teacher) : make_world(c.teacher);
      const HttpResult r = call(route.method, fill(route.path, w), fill(route.body, w), cookies[caller], route.content_type);
      EXPECT_EQ(r.status, route.expect[caller])
          << route.method << " " << route.path << " by " << kCallerNames[caller] << ": " << r.body.substr(0, 300);
      EXPECT_EQ(r.header("Cache-Control"), "no-store") << route.method << " " << route.path << " by " << kCallerNames[caller];
    }
  }
  // Every records route of the OpenAPI document is in the table.
  const json doc = body_of(call("GET", "/api/v1/openapi.json"));
  for (const auto& [path, methods] : doc["paths"].items()) {
    if (!path.starts_with("/api/v1/children") && !path.starts_with("/api/v1/drills") && !path.starts_with("/api/v1/me/assignments") &&
        !path.starts_with("/api/v1/me/attempts") && path != "/api/v1/analysis")
      continue;
    for (const auto& [method, op] : methods.items()) {
      std::string upper = method;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      std::string pattern = path;
      for (const auto& [from, to] :
           std::vector<std::pair<std::string, std::string>>{{"{id}/records/{record}", "{child}/records/{record}"},
                                                            {"{id}/assignments/{assignment}", "{child}/assignments/{assignment}"},
                                                            {"{id}/attempts/{attempt}", "{child}/attempts/{attempt}"}})
        if (auto at = pattern.find(from); at != std::string::npos) pattern.replace(at, from.size(), to);
      if (pattern.starts_with("/api/v1/children/{id}")) pattern.replace(17, 4, "{child}");
      if (pattern == "/api/v1/drills/{id}") pattern = upper == "DELETE" ? "/api/v1/drills/{free_drill}" : "/api/v1/drills/{drill}";
      if (pattern == "/api/v1/me/assignments/{id}/plays") pattern = "/api/v1/me/assignments/{assignment}/plays";
      if (pattern == "/api/v1/me/assignments/{id}/attempts") pattern = "/api/v1/me/assignments/{assignment}/attempts";
      if (pattern == "/api/v1/me/attempts/{id}/audio") pattern = "/api/v1/me/attempts/{attempt}/audio";
      if (pattern == "/api/v1/me/attempts/{id}") pattern = "/api/v1/me/attempts/{attempt}";
      EXPECT_TRUE(covered.contains({upper, pattern})) << upper << " " << path << " is documented but not in the table";
    }
  }
}

TEST_F(RecordsApiTest, IdsThatAreNotIntegersOrNameNothingAnswer404) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher);
  for (const char* path : {"/api/v1/children/abc", "/api/v1/children/0", "/api/v1/children/-3", "/api/v1/children/99999999",
                           "/api/v1/children/1e3/records", "/api/v1/drills/x"})
    EXPECT_EQ(call("GET", path, "", c.admin).status, 404) << path;
  EXPECT_EQ(call("DELETE", w.base() + "/records/99999999", "", c.teacher).status, 404);
  EXPECT_EQ(call("GET", w.base() + "/records/nope/audio", "", c.teacher).status, 404);
  EXPECT_EQ(call("DELETE", w.base() + "/assignments/99999999", "", c.teacher).status, 404);
  // Another teacher's child and a missing one get the very same answer.
  const HttpResult other = call("GET", "/api/v1/children/" + std::to_string(w.child), "", c.other_teacher);
  const HttpResult missing = call("GET", "/api/v1/children/99999999", "", c.other_teacher);
  EXPECT_EQ(other.status, 404);
  EXPECT_EQ(body_of(other)["error"], body_of(missing)["error"]);
  // A record of one child reached through another child's path is not found either.
  const World v = make_world(c.teacher);
  EXPECT_EQ(call("GET", v.base() + "/records/" + std::to_string(w.record) + "/audio", "", c.teacher).status, 404);
  EXPECT_EQ(call("DELETE", v.base() + "/assignments/" + std::to_string(w.assignment), "", c.teacher).status, 404);
}

// Bad bodies -------------------------------------------------------------------------------------------------

struct BadBody {
  std::string body;
  int status;
  std::string names;  // in the detail
  std::string content_type = "application/json";
};

// Each bad body answers status naming the field, and the state read before and after is the same.
void expect_refused(const std::string& method, const std::string& path, const std::string& cookie, const std::vector<BadBody>& cases,
                    const std::function<std::string()>& state) {
  for (const BadBody& b : cases) {
    const std::string before = state();
    const HttpResult r = call(method, path, b.body, cookie, b.content_type);
    EXPECT_EQ(r.status, b.status) << method << " " << path << " " << b.body.substr(0, 200) << " -> " << r.body;
    const json j = body_of(r);
    EXPECT_TRUE(j.is_object() && j.contains("error") && j.contains("detail")) << r.body;
    if (j.is_object() && j.contains("detail")) {
      EXPECT_NE(j["detail"].get<std::string>().find(b.names), std::string::npos)
          << method << " " << path << " " << b.body.substr(0, 200) << ": the detail should name '" << b.names << "': " << r.body;
    }
    EXPECT_EQ(state(), before) << method << " " << path << " " << b.body.substr(0, 200) << " changed what is stored";
  }
}

TEST_F(RecordsApiTest, BadChildBodiesAreRefusedNamingTheFieldAndStoreNothing) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher);
  const auto children = [&] { return call("GET", "/api/v1/children", "", c.admin).body; };
  const auto with = [](const std::function<void(json&)>& change) {
    json b = new_child_body();
    change(b);
    return b.dump();
  };
  expect_refused("POST", "/api/v1/children", c.admin,
                 {{"[]", 422, "body"},
                  {"{\"pseudonym\":", 400, ""},
                  {new_child_body().dump(), 415, "application/json", "text/plain"},
                  {with([](json& b) { b["pseudonym"] = 5; }), 422, "pseudonym"},
                  {with([](json& b) { b["pseudonym"] = ""; }), 422, "pseudonym"},
                  {with([](json& b) { b["pseudonym"] = std::string(65, 'x'); }), 422, "pseudonym"},
                  {with([](json& b) { b.erase("birth_year"); }), 422, "birth_year"},
                  {with([](json& b) { b["birth_year"] = "2018"; }), 422, "birth_year"},
                  {with([](json& b) { b["birth_year"] = 2018.5; }), 422, "birth_year"},
                  {with([](json& b) { b["birth_year"] = 1890; }), 422, "birth_year"},
                  {with([](json& b) { b["birth_year"] = true; }), 422, "birth_year"},
                  {with([](json& b) { b["hearing"] = "deaf"; }), 422, "hearing"},
                  {with([](json& b) { b["notes"] = 7; }), 422, "notes"},
                  {with([](json& b) { b.erase("consent"); }), 422, "consent"},
                  {with([](json& b) { b["consent"] = "yes"; }), 422, "consent"},
                  {with([](json& b) { b["consent"]["given_by"] = "uncle"; }), 422, "consent.given_by"},
                  {with([](json& b) { b["consent"]["date"] = "2024-13-01"; }), 422, "consent.date"},
                  {with([](json& b) { b["consent"]["date"] = "2999-01-01"; }), 422, "consent.date"},
                  {with([](json& b) { b["consent"]["witness"] = "x"; }), 422, "witness"},
                  {with([](json& b) { b["legal_name"] = "Wang Xiaoming"; }), 422, "legal_name"},
                  {with([](json& b) { b["teacher_ids"] = {"x"}; }), 422, "teacher_ids[0]"},
                  {with([&](json& b) { b["teacher_ids"] = {c.rater_id}; }), 422, "teacher_ids"}},
                 children);
  // Only an admin names a child's teachers.
  expect_refused("POST", "/api/v1/children", c.teacher,
                 {{with([&](json& b) { b["teacher_ids"] = {c.other_teacher_id}; }), 403, "teacher_ids"}}, children);

  const auto stored = [&] { return export_of(w); };
  expect_refused("PATCH", w.base(), c.teacher,
                 {{"{}", 422, "body"},
                  {"[1]", 422, "body"},
                  {R"({"notes":"x")", 400, ""},
                  {R"({"notes":"x"})", 415, "application/json", "text/plain"},
                  {R"({"birth_year":"x"})", 422, "birth_year"},
                  {R"({"birth_year":2101})", 422, "birth_year"},
                  {R"({"hearing":"loud"})", 422, "hearing"},
                  {R"({"pseudonym":""})", 422, "pseudonym"},
                  {R"({"pseudonym":null})", 422, "pseudonym"},
                  {R"({"notes":"fine","colour":"red"})", 422, "colour"},
                  {json{{"teacher_ids", {c.other_teacher_id}}}.dump(), 403, "teacher_ids"}},
                 stored);
  expect_refused("PATCH", w.base(), c.admin,
                 {{R"({"teacher_ids":[0]})", 422, "teacher_ids[0]"},
                  {R"({"teacher_ids":"1"})", 422, "teacher_ids"},
                  {json{{"teacher_ids", {c.teacher_id, c.teacher_id}}}.dump(), 422, "teacher_ids[1]"},
                  {json{{"teacher_ids", {c.rater_id}}}.dump(), 422, "teacher_ids"}},
                 stored);
  // And a good patch does change it: an admin sets the teachers.
  const HttpResult set = call("PATCH", w.base(), json{{"teacher_ids", {c.teacher_id, c.other_teacher_id}}}.dump(), c.admin);
  ASSERT_EQ(set.status, 200) << set.body;
  EXPECT_EQ(body_of(set)["child"]["teacher_ids"], json({c.teacher_id, c.other_teacher_id}));
  EXPECT_EQ(call("GET", w.base(), "", c.other_teacher).status, 200);
}

TEST_F(RecordsApiTest, BadRecordBodiesAndAudioAreRefusedAndStoreNothing) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher);
  const auto stored = [&] { return export_of(w); };
  expect_refused("POST", w.base() + "/records", c.teacher,
                 {{"[1]", 422, "body"},
                  {R"({"target":"zhi1")", 400, ""},
                  {R"({"target":"zhi1","produced":"zi1"})", 415, "application/json", "text/plain"},
                  {R"({"target":"zhi1"})", 422, "produced"},
                  {R"({"produced":"zi1"})", 422, "target"},
                  {R"({"target":1,"produced":"zi1"})", 422, "target"},
                  {R"({"target":"zhi1","produced":["zi1"]})", 422, "produced"},
                  {R"({"target":"zhx1","produced":"zi1"})", 422, "target"},
                  {R"({"target":"zhi1","produced":"qqq9"})", 422, "produced"},
                  {R"({"target":"zhi1 shi4","produced":"zi1"})", 422, "produced"},
                  {R"({"target":"zhi1","produced":"zi1","date":"2024-02-30"})", 422, "date"},
                  {R"({"target":"zhi1","produced":"zi1","date":"4 March"})", 422, "date"},
                  {R"({"target":"zhi1","produced":"zi1","date":")" + today_utc(3) + "\"}", 422, "date"},
                  {R"({"target":"zhi1","produced":"zi1","date":20240304})", 422, "date"},
                  {R"({"target":"zhi1","produced":"zi1","note":7})", 422, "note"},
                  {R"({"target":"zhi1","produced":"zi1","note":")" + std::string(501, 'n') + "\"}", 422, "note"},
                  {R"({"target":"zhi1","produced":"zi1","kinds":["tone"]})", 422, "kinds"}},
                 stored);
  const std::string audio = w.base() + "/records/" + std::to_string(w.record) + "/audio";
  std::string big = pcm16_wav((1'000'001 - 44) / 2);
  big.resize(1'000'001, '\0');
  std::string bad_rate = pcm16_wav(100);  // 96000 Hz: the rate's little-endian bytes 00 77 01 00
  bad_rate[24] = '\x00';
  bad_rate[25] = '\x77';
  bad_rate[26] = '\x01';
  expect_refused("PUT", audio, c.teacher,
                 {{pcm16_wav(100), 415, "audio/wav", "application/octet-stream"},
                  {pcm16_wav(100), 415, "audio/wav", "application/json"},
                  {pcm16_wav(100), 415, "audio/wav", ""},
                  {big, 413, "1000000", "audio/wav"},
                  {"this is not a wav file at all, just text", 422, "audio", "audio/wav"},
                  {bad_rate, 422, "audio", "audio/wav"},
                  {"RIFF", 422, "audio", "audio/x-wav"}},
                 stored);
  // The other spellings of the type are taken, and the bytes come back as they went.
  const std::string fresh = pcm16_wav(1234);
  for (const char* type : {"audio/x-wav", "audio/wave", "Audio/WAV; codecs=1"}) {
    const HttpResult put = call("PUT", audio, fresh, c.teacher, type);
    ASSERT_EQ(put.status, 200) << type << " " << put.body;
    EXPECT_EQ(body_of(put)["record"]["audio_bytes"], fresh.size());
    EXPECT_TRUE(body_of(put)["record"]["has_audio"].get<bool>());
  }
  const HttpResult got = call("GET", audio, "", c.teacher);
  EXPECT_EQ(got.status, 200);
  EXPECT_EQ(got.content_type, "audio/wav");
  EXPECT_EQ(got.body, fresh);
  EXPECT_EQ(got.header("Cache-Control"), "no-store");
  // The export carries it as base64.
  const json exported = json::parse(export_of(w));
  ASSERT_EQ(exported["records"].size(), 1u);
  EXPECT_EQ(base64_decode(exported["records"][0]["audio"].get<std::string>()), fresh);
}

TEST_F(RecordsApiTest, BadDrillAssignmentAndPlayBodiesAreRefusedAndStoreNothing) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher);
  const auto drills = [&] { return call("GET", "/api/v1/drills", "", c.teacher).body; };
  const auto item = [](const std::string& fields) { return R"({"name":"d","items":[{"text":"zhi1")" + fields + "}]}"; };
  json many = {{"name", "long"}, {"items", json::array()}};
  for (int i = 0; i < 101; ++i) many["items"].push_back({{"text", "zhi1"}});
  const std::vector<BadBody> bad_drills = {{"[]", 422, "body"},
                                           {R"({"name":"d","items":[{"text":"zhi1"}])", 400, ""},
                                           {R"({"name":"d","items":[{"text":"zhi1"}]})", 415, "application/json", "text/plain"},
                                           {R"({"items":[{"text":"zhi1"}]})", 422, "name"},
                                           {R"({"name":"","items":[{"text":"zhi1"}]})", 422, "name"},
                                           {R"({"name":"d"})", 422, "items"},
                                           {R"({"name":"d","items":[]})", 422, "items"},
                                           {R"({"name":"d","items":{"text":"zhi1"}})", 422, "items"},
                                           {R"({"name":"d","items":["zhi1"]})", 422, "items[0]"},
                                           {many.dump(), 422, "items"},
                                           {item(R"(,"repetitions":0)"), 422, "items[0].repetitions"},
                                           {item(R"(,"repetitions":21)"), 422, "items[0].repetitions"},
                                           {item(R"(,"repetitions":"3")"), 422, "items[0].repetitions"},
                                           {item(R"(,"repetitions":2.5)"), 422, "items[0].repetitions"},
                                           {item(R"(,"pair_with":5)"), 422, "items[0].pair_with"},
                                           {item(R"(,"pair_with":"zzx9")"), 422, "items[0].pair_with"},
                                           {item(R"(,"colour":"red")"), 422, "colour"},
                                           {R"({"name":"d","items":[{"text":"zhx1"}]})", 422, "items[0].text"},
                                           {R"({"name":"d","source":"magic","items":[{"text":"zhi1"}]})", 422, "source"},
                                           {R"({"name":"d","owner":3,"items":[{"text":"zhi1"}]})", 422, "owner"}};
  expect_refused("POST", "/api/v1/drills", c.teacher, bad_drills, drills);
  expect_refused("PUT", "/api/v1/drills/" + std::to_string(w.drill), c.teacher, bad_drills, drills);
  // An assigned drill is not deleted.
  const HttpResult assigned = call("DELETE", "/api/v1/drills/" + std::to_string(w.drill), "", c.teacher);
  EXPECT_EQ(assigned.status, 409) << assigned.body;

  const std::int64_t others =
      id_of(call("POST", "/api/v1/drills", R"({"name":"theirs","items":[{"text":"si4"}]})", c.other_teacher), "drill");
  const auto stored = [&] { return export_of(w); };
  const auto assignment = [](const json& drill_id, const json& due) { return json{{"drill_id", drill_id}, {"due_date", due}}.dump(); };
  expect_refused("POST", w.base() + "/assignments", c.teacher,
                 {{"[]", 422, "body"},
                  {assignment(w.drill, "2099-12-31"), 415, "application/json", "text/plain"},
                  {assignment(std::to_string(w.drill), "2099-12-31"), 422, "drill_id"},
                  {assignment(0, "2099-12-31"), 422, "drill_id"},
                  {assignment(99999999, "2099-12-31"), 422, "drill_id"},
                  {assignment(others, "2099-12-31"), 422, "drill_id"},
                  {assignment(w.drill, "2000-01-01"), 422, "due_date"},
                  {assignment(w.drill, "soon"), 422, "due_date"},
                  {assignment(w.drill, 20991231), 422, "due_date"},
                  {json{{"drill_id", w.drill}}.dump(), 422, "due_date"},
                  {json{{"drill_id", w.drill}, {"due_date", "2099-12-31"}, {"priority", 1}}.dump(), 422, "priority"}},
                 stored);

  const std::string child = child_signs_in(w, c.teacher);
  const std::string plays = "/api/v1/me/assignments/" + std::to_string(w.assignment) + "/plays";
  expect_refused("POST", plays, child,
                 {{"{}", 422, "event"},
                  {R"({"event":"play","item":0})", 415, "application/json", "text/plain"},
                  {R"({"event":"jump"})", 422, "event"},
                  {R"({"event":"play"})", 422, "item"},
                  {R"({"event":"play","item":2})", 422, "item"},
                  {R"({"event":"play","item":-1})", 422, "item"},
                  {R"({"event":"play","item":"0"})", 422, "item"},
                  {R"({"event":"complete","item":0})", 422, "item"},
                  {R"({"event":"play","item":0,"at_s":5})", 422, "at_s"}},
                 stored);
  EXPECT_EQ(call("POST", "/api/v1/me/assignments/99999999/plays", R"({"event":"play","item":0})", child).status, 404);

  for (const char* query : {"children=x", "children=", "children=1,,2", "children=-1", "children=1;2"})
    EXPECT_EQ(call("GET", std::string("/api/v1/analysis?") + query, "", c.teacher).status, 400) << query;
}

// Audit, erasure ---------------------------------------------------------------------------------------------

TEST_F(RecordsApiTest, ReadsAndChangesAreAuditedWithIdsNeverContent) {
  const Clinic& c = clinic();
  const std::string pseudonym = "审计测试小红";
  const World w = make_world(c.teacher, pseudonym);
  const std::string record = std::to_string(w.record);
  ASSERT_EQ(call("GET", w.base(), "", c.teacher).status, 200);
  ASSERT_EQ(call("PATCH", w.base(), R"({"notes":"private note about hearing"})", c.teacher).status, 200);
  ASSERT_EQ(call("GET", w.base() + "/records", "", c.teacher).status, 200);
  ASSERT_EQ(call("GET", w.base() + "/records/" + record + "/audio", "", c.teacher).status, 200);
  ASSERT_EQ(call("GET", w.base() + "/analysis", "", c.teacher).status, 200);
  ASSERT_EQ(call("GET", w.base() + "/export", "", c.admin).status, 200);
  ASSERT_EQ(call("GET", w.base() + "/assignments", "", c.teacher).status, 200);
  const std::string child = child_signs_in(w, c.teacher);
  ASSERT_EQ(call("GET", "/api/v1/me/assignments", "", child).status, 200);
  const std::string plays = "/api/v1/me/assignments/" + std::to_string(w.assignment) + "/plays";
  ASSERT_EQ(call("POST", plays, R"({"event":"play","item":0})", child).status, 201);
  ASSERT_EQ(call("POST", plays, R"({"event":"complete"})", child).status, 201);
  ASSERT_EQ(call("DELETE", w.base() + "/records/" + record, "", c.teacher).status, 204);
  ASSERT_EQ(call("DELETE", w.base() + "/assignments/" + std::to_string(w.assignment), "", c.teacher).status, 204);
  ASSERT_EQ(call("DELETE", "/api/v1/drills/" + std::to_string(w.free_drill), "", c.teacher).status, 204);
  ASSERT_EQ(call("DELETE", w.base() + "/codes", "", c.teacher).status, 200);
  ASSERT_EQ(call("DELETE", w.base(), "", c.teacher).status, 204);

  // The whole log, page by page (newest first).
  std::string log;
  std::set<std::tuple<std::string, std::string, std::int64_t, std::int64_t>> seen;  // action, kind, id, actor
  for (std::int64_t before = 0;;) {
    const HttpResult page = call("GET", "/api/v1/audit?limit=1000&before=" + std::to_string(before), "", c.admin);
    ASSERT_EQ(page.status, 200) << page.body;
    log += page.body;
    const json entries = body_of(page)["entries"];
    for (const json& e : entries)
      seen.emplace(e["action"], e["object_kind"], e["object_id"].get<std::int64_t>(), e["actor_user_id"].get<std::int64_t>());
    if (entries.size() < 1000) break;
    before = entries.back()["id"].get<std::int64_t>();
  }
  const std::int64_t t = c.teacher_id;
  const std::int64_t admin = user_id(c.admin);
  const std::vector<std::tuple<std::string, std::string, std::int64_t, std::int64_t>> expected = {
      {"create", "child", w.child, t},
      {"create", "record", w.record, t},
      {"update", "audio", w.record, t},
      {"create", "drill", w.drill, t},
      {"create", "assignment", w.assignment, t},
      {"read", "child", w.child, t},
      {"update", "child", w.child, t},
      {"read", "record", w.record, t},
      {"read", "audio", w.record, t},
      {"read", "analysis", w.child, t},
      {"export", "child", w.child, admin},
      {"read", "assignment", w.assignment, t},
      {"issue_code", "child_code", w.child, t},
      {"read", "assignment", w.assignment, w.child},
      {"play", "assignment", w.assignment, w.child},
      {"complete", "assignment", w.assignment, w.child},
      {"delete", "record", w.record, t},
      {"delete", "assignment", w.assignment, t},
      {"delete", "drill", w.free_drill, t},
      {"revoke_codes", "child_code", w.child, t},
      {"erase", "child", w.child, t}};
  for (const auto& e : expected)
    EXPECT_TRUE(seen.contains(e)) << "no audit entry (" << std::get<0>(e) << ", " << std::get<1>(e) << ", " << std::get<2>(e)
                                  << ") by user " << std::get<3>(e);
  for (const std::string& content : {pseudonym, std::string("private note"), std::string("zhi1"), std::string("cochlear")})
    EXPECT_EQ(log.find(content), std::string::npos) << "the audit log holds content: " << content;
}

TEST_F(RecordsApiTest, EraseRemovesEverythingAndTheCodeNoLongerSignsIn) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher);
  const HttpResult code = call("POST", w.base() + "/codes", "", c.teacher);
  ASSERT_EQ(code.status, 201);
  const std::string typed = body_of(code)["code"];
  const HttpResult in = call("POST", "/api/v1/session/child", json{{"code", typed}}.dump());
  ASSERT_EQ(in.status, 201);
  const std::string device = in.header("Set-Cookie").substr(0, in.header("Set-Cookie").find(';'));
  ASSERT_EQ(call("GET", "/api/v1/me/assignments", "", device).status, 200);
  const json before = json::parse(export_of(w));
  EXPECT_EQ(before["records"].size(), 1u);
  EXPECT_EQ(before["assignments"].size(), 1u);
  EXPECT_EQ(before["drills"].size(), 1u);
  EXPECT_EQ(before["child_codes"].size(), 1u);
  EXPECT_EQ(before["child"]["pseudonym"], "小明");
  // The export holds the child's own audit entries (its device's sign-in, with the device's address) and sessions.
  ASSERT_FALSE(before["audit"].empty()) << before.dump().substr(0, 400);
  EXPECT_EQ(before["audit"][0]["action"], "login");
  EXPECT_EQ(before["audit"][0]["address"], "127.0.0.1");
  ASSERT_EQ(before["sessions"].size(), 1u);
  EXPECT_EQ(before["sessions"][0]["address"], "127.0.0.1");
  EXPECT_FALSE(before["sessions"][0].contains("token_hash"));
  // The addresses of those entries as the admin's audit log shows them, each fetched by its id.
  const auto own_addresses = [&] {
    std::vector<std::string> out;
    for (const json& own : before["audit"]) {
      const std::string page = "/api/v1/audit?limit=1&before=" + std::to_string(own["id"].get<std::int64_t>() + 1);
      const json entries = body_of(call("GET", page, "", c.admin))["entries"];
      if (entries.size() == 1 && entries[0]["id"] == own["id"] && entries[0]["actor_user_id"] == w.child)
        out.push_back(entries[0]["address"]);
    }
    return out;
  };
  ASSERT_EQ(own_addresses().size(), before["audit"].size());
  EXPECT_EQ(own_addresses().front(), "127.0.0.1");

  ASSERT_EQ(call("DELETE", w.base(), "", c.teacher).status, 204);
  // Its entries stay (ids only), their device addresses go.
  const std::vector<std::string> after = own_addresses();
  EXPECT_EQ(after.size(), before["audit"].size());
  for (const std::string& address : after) EXPECT_EQ(address, "") << "an erased child's device address is still in the audit log";
  // The erase's pages left the WAL too, after the commit (no copy of the audio stays in it).
  EXPECT_EQ(std::filesystem::file_size(server().db().string() + "-wal"), 0u) << "the WAL was truncated after the erase";
  EXPECT_EQ(call("GET", w.base() + "/export", "", c.admin).status, 404);
  EXPECT_EQ(call("GET", w.base(), "", c.admin).status, 404);
  EXPECT_EQ(call("GET", w.base() + "/records", "", c.admin).status, 404);
  EXPECT_EQ(call("GET", w.base() + "/records/" + std::to_string(w.record) + "/audio", "", c.admin).status, 404);
  EXPECT_EQ(call("DELETE", w.base(), "", c.admin).status, 404);
  EXPECT_EQ(call("GET", "/api/v1/me/assignments", "", device).status, 401) << "the child's device is signed out";
  EXPECT_EQ(call("POST", "/api/v1/session/child", json{{"code", typed}}.dump()).status, 401) << "the code no longer signs in";
  const json list = body_of(call("GET", "/api/v1/children", "", c.admin));
  for (const json& child : list["children"]) EXPECT_NE(child["id"], w.child);
  // The drill it was assigned is the teacher's and stays; now unassigned, it can go.
  EXPECT_EQ(call("DELETE", "/api/v1/drills/" + std::to_string(w.drill), "", c.teacher).status, 204);
}

TEST_F(RecordsApiTest, RevokingCodesSignsTheDevicesOut) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher);
  const std::string device = child_signs_in(w, c.teacher);
  ASSERT_EQ(call("GET", "/api/v1/me/assignments", "", device).status, 200);
  const HttpResult revoked = call("DELETE", w.base() + "/codes", "", c.teacher);
  ASSERT_EQ(revoked.status, 200);
  EXPECT_EQ(body_of(revoked)["revoked"], 1);
  EXPECT_EQ(call("GET", "/api/v1/me/assignments", "", device).status, 401);
}

// Analysis, proposed drill, assignment played ----------------------------------------------------------------

int cell(const json& confusion, const std::string& row, const std::string& column) {
  const std::vector<std::string> labels = confusion["labels"];
  const auto r = std::find(labels.begin(), labels.end(), row), c = std::find(labels.begin(), labels.end(), column);
  if (r == labels.end() || c == labels.end()) return -1;
  return confusion["counts"][r - labels.begin()][c - labels.begin()];
}

// The integer a query of the store answers (a count), -1 with a failure when it answers none.
std::int64_t count_in(store::Database& db, const std::string& sql) {
  auto stmt = db.prepare(sql);
  EXPECT_TRUE(stmt) << sql;
  if (!stmt) return -1;
  auto row = stmt->step();
  EXPECT_TRUE(row && *row) << sql;
  return stmt->integer(0);
}

std::int64_t child_with_records(const std::string& teacher, const std::vector<std::array<std::string, 3>>& records) {
  const std::int64_t child = id_of(call("POST", "/api/v1/children", new_child_body().dump(), teacher), "child");
  for (const auto& [target, produced, date] : records) {
    const HttpResult r = call("POST", "/api/v1/children/" + std::to_string(child) + "/records",
                              json{{"target", target}, {"produced", produced}, {"date", date}}.dump(), teacher);
    EXPECT_EQ(r.status, 201) << target << " " << produced << ": " << r.body;
  }
  return child;
}

// A child with more records than a page: the default page is the newest 50 with `more` and `next`; following
// `next` reads every record once, newest first (by date, then id), and the last page says none follow. Only the
// records answered are audited. Bad paging parameters answer 400 naming the parameter and change nothing.
TEST_F(RecordsApiTest, RecordsArePagedNewestFirstAndEachPageAuditsItsOwn) {
  const Clinic& c = clinic();
  std::vector<std::array<std::string, 3>> made;
  for (int i = 0; i < 121; ++i)
    made.push_back({"zhi1", i % 3 ? "zi1" : "zhi1", "2024-03-" + std::string(i % 28 < 9 ? "0" : "") + std::to_string(1 + i % 28)});
  const std::int64_t child = child_with_records(c.teacher, made);
  const std::string base = "/api/v1/children/" + std::to_string(child) + "/records";
  auto db = store::Database::open(server().db());
  ASSERT_TRUE(db) << db.error().message;
  const auto count = [&](const std::string& sql) { return count_in(*db, sql); };
  const std::string audited_reads =
      "SELECT count(*) FROM audit_log WHERE action = 'read' AND object_kind = 'record' AND object_id IN"
      " (SELECT id FROM error_records WHERE child_id = " +
      std::to_string(child) + ")";
  ASSERT_EQ(count(audited_reads), 0);

  const HttpResult first = call("GET", base, "", c.teacher);
  ASSERT_EQ(first.status, 200) << first.body;
  const json page = body_of(first);
  ASSERT_EQ(page["records"].size(), 50u) << "the default page";
  EXPECT_EQ(page["more"], true);
  ASSERT_TRUE(page["next"].is_string()) << page.dump().substr(0, 200);
  EXPECT_EQ(count(audited_reads), 50) << "one entry per record answered, not per record of the child";

  std::vector<std::pair<std::string, std::int64_t>> seen;
  std::string next = "";
  std::vector<std::size_t> sizes;
  for (int pages = 0; pages < 10; ++pages) {
    const HttpResult r = call("GET", base + "?limit=40" + (next.empty() ? "" : "&before=" + next), "", c.teacher);
    ASSERT_EQ(r.status, 200) << r.body;
    const json p = body_of(r);
    sizes.push_back(p["records"].size());
    for (const json& rec : p["records"]) seen.emplace_back(rec["date"].get<std::string>(), rec["id"].get<std::int64_t>());
    if (!p["more"].get<bool>()) {
      EXPECT_TRUE(p["next"].is_null());
      break;
    }
    next = p["next"].get<std::string>();
  }
  EXPECT_EQ(sizes, (std::vector<std::size_t>{40, 40, 40, 1}));
  ASSERT_EQ(seen.size(), made.size());
  EXPECT_TRUE(std::is_sorted(seen.rbegin(), seen.rend())) << "newest first, by date then id";
  EXPECT_EQ(std::set(seen.begin(), seen.end()).size(), made.size()) << "each record once";
  EXPECT_EQ(body_of(call("GET", base + "?limit=200", "", c.teacher))["records"].size(), made.size());
  EXPECT_EQ(body_of(call("GET", base + "?limit=1", "", c.teacher))["records"][0]["id"], seen.front().second);

  const std::int64_t entries = count("SELECT count(*) FROM audit_log");
  for (const auto& [query, parameter] : std::vector<std::pair<std::string, std::string>>{{"?limit=0", "limit"},
                                                                                         {"?limit=201", "limit"},
                                                                                         {"?limit=ten", "limit"},
                                                                                         {"?limit=", "limit"},
                                                                                         {"?limit=-5", "limit"},
                                                                                         {"?limit=5&before=yesterday", "before"},
                                                                                         {"?before=2024-02-30.7", "before"},
                                                                                         {"?before=2024-03-01.x", "before"},
                                                                                         {"?before=", "before"},
                                                                                         {"?page=2", "page"},
                                                                                         {"?offset=50", "offset"}}) {
    const HttpResult r = call("GET", base + query, "", c.teacher);
    EXPECT_EQ(r.status, 400) << query << " -> " << r.body;
    const json j = body_of(r);
    EXPECT_EQ(j.value("error", ""), "bad_query") << query << " -> " << r.body;
    EXPECT_TRUE(j.value("detail", "").starts_with(parameter + ":")) << query << " should name " << parameter << ": " << r.body;
  }
  EXPECT_EQ(count("SELECT count(*) FROM audit_log"), entries) << "a refused query reads nothing";
  EXPECT_EQ(count("SELECT count(*) FROM error_records WHERE child_id = " + std::to_string(child)), 121);
  EXPECT_EQ(call("GET", base + "?limit=5", "", c.other_teacher).status, 404) << "another teacher's child, paged or not";
}

TEST_F(RecordsApiTest, AnalysisCountsHandMadeRecords) {
  const Clinic& c = clinic();
  // 2024-03-04 is a Monday of ISO week 10, 2024-03-11 of week 11.
  const std::int64_t child = child_with_records(c.teacher, {{"zhi1", "zi1", "2024-03-04"},
                                                            {"zhi1", "zi1", "2024-03-04"},
                                                            {"zhi1", "zhi1", "2024-03-11"},
                                                            {"zi1", "zhi1", "2024-03-11"},
                                                            {"shi4", "shi4", "2024-03-11"},
                                                            {"ma1", "ma3", "2024-03-11"}});
  const std::string base = "/api/v1/children/" + std::to_string(child);
  const json records = body_of(call("GET", base + "/records", "", c.teacher))["records"];
  ASSERT_EQ(records.size(), 6u);  // newest first
  EXPECT_EQ(records[0]["kinds"], json({"tone"}));
  EXPECT_EQ(records[1]["kinds"], json::array()) << "a correct attempt has no kinds";
  EXPECT_EQ(records[5]["kinds"], json({"retroflex"}));

  const HttpResult r = call("GET", base + "/analysis", "", c.teacher);
  ASSERT_EQ(r.status, 200) << r.body;
  const json a = body_of(r);
  EXPECT_EQ(a["attempts"], 6);
  EXPECT_EQ(a["errors"], 4);
  // By rate, then errors, then text: ma1 1/1, zi1 1/1, zhi1 2/3.
  ASSERT_EQ(a["fallible_texts"].size(), 3u) << a["fallible_texts"];
  EXPECT_EQ(a["fallible_texts"][0]["text"], "ma1");
  EXPECT_EQ(a["fallible_texts"][1]["text"], "zi1");
  EXPECT_EQ(a["fallible_texts"][2]["text"], "zhi1");
  EXPECT_EQ(a["fallible_texts"][2]["attempts"], 3);
  EXPECT_EQ(a["fallible_texts"][2]["errors"], 2);
  EXPECT_NEAR(a["fallible_texts"][2]["rate"].get<double>(), 2.0 / 3.0, 1e-9);
  ASSERT_EQ(a["confusable_pairs"].size(), 2u) << a["confusable_pairs"];
  // Typed in pinyin: no Hanzi beside them.
  EXPECT_EQ(a["confusable_pairs"][0],
            json({{"a", "zhi1"}, {"b", "zi1"}, {"a_heard_as_b", 2}, {"b_heard_as_a", 1}, {"count", 3}, {"a_hanzi", ""}, {"b_hanzi", ""}}));
  EXPECT_EQ(a["confusable_pairs"][1],
            json({{"a", "ma1"}, {"b", "ma3"}, {"a_heard_as_b", 1}, {"b_heard_as_a", 0}, {"count", 1}, {"a_hanzi", ""}, {"b_hanzi", ""}}));
  EXPECT_EQ(a["fallible_texts"][0]["hanzi"], "");
  // Syllables: target zh heard as z twice, z as zh once; tone 1 as tone 3 once.
  EXPECT_EQ(cell(a["confusion"]["initials"], "zh", "z"), 2);
  EXPECT_EQ(cell(a["confusion"]["initials"], "z", "zh"), 1);
  EXPECT_EQ(cell(a["confusion"]["initials"], "zh", "zh"), 1);
  EXPECT_EQ(cell(a["confusion"]["initials"], "sh", "sh"), 1);
  EXPECT_EQ(cell(a["confusion"]["tones"], "1", "3"), 1);
  EXPECT_EQ(cell(a["confusion"]["tones"], "1", "1"), 4);
  ASSERT_EQ(a["weeks"].size(), 2u) << a["weeks"];
  EXPECT_EQ(a["weeks"][0], json({{"week", "2024-W10"}, {"attempts", 2}, {"errors", 2}, {"by_kind", {{"retroflex", 2}}}}));
  EXPECT_EQ(a["weeks"][1], json({{"week", "2024-W11"}, {"attempts", 4}, {"errors", 2}, {"by_kind", {{"retroflex", 1}, {"tone", 1}}}}));
  EXPECT_FALSE(a["units"].empty());

  // A group adds the children's attempts; progress shows the same weeks.
  const std::int64_t second = child_with_records(c.teacher, {{"si4", "shi4", "2024-03-11"}});
  const HttpResult group = call("GET", "/api/v1/analysis?children=" + std::to_string(child) + "," + std::to_string(second), "", c.teacher);
  ASSERT_EQ(group.status, 200) << group.body;
  EXPECT_EQ(body_of(group)["attempts"], 7);
  EXPECT_EQ(body_of(group)["errors"], 5);
  EXPECT_EQ(body_of(group)["children"], json({child, second}));
  EXPECT_EQ(call("GET", "/api/v1/analysis?children=" + std::to_string(child), "", c.other_teacher).status, 404);
  const json all = body_of(call("GET", "/api/v1/analysis", "", c.teacher));
  EXPECT_GE(all["attempts"].get<int>(), 7);
  const json progress = body_of(call("GET", base + "/progress", "", c.teacher));
  EXPECT_EQ(progress["weeks"], a["weeks"]);
  EXPECT_EQ(progress["units"], a["units"]);
}

TEST_F(RecordsApiTest, ProposedDrillTakesTheTopPairsThenTheTextsInNoPair) {
  const Clinic& c = clinic();
  const std::string d = "2024-03-04";
  const std::int64_t child = child_with_records(c.teacher, {{"zhi1", "zi1", d},
                                                            {"zhi1", "zi1", d},
                                                            {"zhi1", "zi1", d},
                                                            {"chi1", "ci1", d},
                                                            {"chi1", "ci1", d},
                                                            {"shi1", "si1", d},
                                                            {"shi1", "si1", d},
                                                            {"ri4", "li4", d},
                                                            {"ma1", "ma3", d},
                                                            {"ba1", "pa1", d}});
  const HttpResult r = call("GET", "/api/v1/children/" + std::to_string(child) + "/proposed-drill", "", c.teacher);
  ASSERT_EQ(r.status, 200) << r.body;
  const json drill = body_of(r)["drill"];
  EXPECT_EQ(drill["source"], "proposed");
  // Pairs by count, then a, then b: the sixth (ma1/ma3) is left out, so its text ma1 comes as a single.
  // Each with the Hanzi its records typed it in: none, for pinyin.
  json expected = json::array({{{"text", "zhi1"}, {"pair_with", "zi1"}, {"repetitions", 3}},
                               {{"text", "chi1"}, {"pair_with", "ci1"}, {"repetitions", 3}},
                               {{"text", "shi1"}, {"pair_with", "si1"}, {"repetitions", 3}},
                               {{"text", "ba1"}, {"pair_with", "pa1"}, {"repetitions", 3}},
                               {{"text", "li4"}, {"pair_with", "ri4"}, {"repetitions", 3}},
                               {{"text", "ma1"}, {"pair_with", ""}, {"repetitions", 2}}});
  for (json& item : expected) item.update({{"hanzi", ""}, {"pair_hanzi", ""}});
  EXPECT_EQ(drill["items"], expected);
  // It is not stored, and it can be: POST it as it came; stored, its items answer the same.
  const HttpResult saved = call("POST", "/api/v1/drills", drill.dump(), c.teacher);
  ASSERT_EQ(saved.status, 201) << saved.body;
  EXPECT_EQ(body_of(saved)["drill"]["items"], expected);

  const std::int64_t correct = child_with_records(c.teacher, {{"zhi1", "zhi1", d}});
  const HttpResult none = call("GET", "/api/v1/children/" + std::to_string(correct) + "/proposed-drill", "", c.teacher);
  EXPECT_EQ(none.status, 422);
  EXPECT_EQ(body_of(none)["error"], "no_errors") << none.body;
  const std::int64_t empty = child_with_records(c.teacher, {});
  EXPECT_EQ(call("GET", "/api/v1/children/" + std::to_string(empty) + "/proposed-drill", "", c.teacher).status, 422);
}

TEST_F(RecordsApiTest, AChildPlaysItsAssignmentAndTheTeacherSeesTheProgress) {
  const Clinic& c = clinic();
  World w = make_world(c.teacher);
  // A second assignment, due later, which the child leaves alone.
  const std::int64_t later =
      id_of(call("POST", w.base() + "/assignments", json{{"drill_id", w.free_drill}, {"due_date", "2099-12-31"}}.dump(), c.teacher),
            "assignment");
  const std::string child = child_signs_in(w, c.teacher);
  const HttpResult mine = call("GET", "/api/v1/me/assignments", "", child);
  ASSERT_EQ(mine.status, 200) << mine.body;
  const json list = body_of(mine)["assignments"];
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["id"], w.assignment);
  ASSERT_EQ(list[0]["drill"]["items"].size(), 2u);
  EXPECT_EQ(list[0]["drill"]["items"][0]["pair_with"], "zi1");

  const std::string plays = "/api/v1/me/assignments/" + std::to_string(w.assignment) + "/plays";
  for (int item : {0, 1, 1}) {
    const HttpResult p = call("POST", plays, json{{"event", "play"}, {"item", item}}.dump(), child);
    ASSERT_EQ(p.status, 201) << p.body;
    EXPECT_EQ(body_of(p)["play"]["item"], item);
    EXPECT_EQ(body_of(p)["assignment"]["completed_s"], 0);
  }
  const HttpResult done = call("POST", plays, R"({"event":"complete"})", child);
  ASSERT_EQ(done.status, 201) << done.body;
  EXPECT_EQ(body_of(done)["play"]["event"], "complete");
  EXPECT_GT(body_of(done)["assignment"]["completed_s"].get<std::int64_t>(), 0);

  // Not completed first.
  const json after = body_of(call("GET", "/api/v1/me/assignments", "", child))["assignments"];
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0]["id"], later);
  EXPECT_EQ(after[1]["id"], w.assignment);

  const HttpResult progress = call("GET", w.base() + "/progress", "", c.teacher);
  ASSERT_EQ(progress.status, 200) << progress.body;
  bool found = false;
  const json seen = body_of(progress);
  for (const json& a : seen["assignments"]) {
    if (a["id"] != w.assignment) continue;
    found = true;
    EXPECT_GT(a["completed_s"].get<std::int64_t>(), 0);
    EXPECT_EQ(a["plays"], 3);
    EXPECT_EQ(a["items_played"], 2);
    EXPECT_EQ(a["item_count"], 2);
  }
  EXPECT_TRUE(found) << progress.body;
  // The child sees only its own: another child's assignment is not found.
  const World other = make_world(c.teacher);
  EXPECT_EQ(
      call("POST", "/api/v1/me/assignments/" + std::to_string(other.assignment) + "/plays", R"({"event":"play","item":0})", child).status,
      404);
}

// Retention --------------------------------------------------------------------------------------------------

TEST_F(RecordsApiTest, RetentionPurgesOldAudioAtStartAndKeepsTheRecords) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher);
  const std::int64_t recent = id_of(call("POST", w.base() + "/records", R"({"target":"shi4","produced":"si4"})", c.teacher), "record");
  ASSERT_EQ(call("PUT", w.base() + "/records/" + std::to_string(recent) + "/audio", pcm16_wav(300), c.teacher, "audio/wav").status, 200);
  {
    // The first record's audio was stored three days ago.
    auto db = store::Database::open(server().db());
    ASSERT_TRUE(db) << db.error().message;
    auto age = db->prepare("UPDATE record_audio SET stored_s = stored_s - 3 * 86400 WHERE record_id = ?1");
    ASSERT_TRUE(age) << age.error().message;
    age->bind(1, w.record);
    ASSERT_TRUE(age->run());
    ASSERT_EQ(db->changes(), 1);
  }
  // A second `fayin serve` on the store of the first.
  ServerProcess purger({"--audio-retention-days", "1"}, server().db());
  ASSERT_TRUE(purger.started()) << purger.output();
  // Logged as the request lines are (stderr, key=value), not on stdout (http/log.hpp).
  EXPECT_NE(purger.log().find("level=info event=retention_purge what=audio deleted=1 retention_days=1"), std::string::npos) << purger.log();
  EXPECT_NE(purger.log().find("level=info event=retention_purge what=sessions_codes_failures deleted="), std::string::npos) << purger.log();
  EXPECT_EQ(purger.stop(), 0) << "SIGTERM stops the server and its retention thread promptly";

  const std::string audio = w.base() + "/records/" + std::to_string(w.record) + "/audio";
  EXPECT_EQ(call("GET", audio, "", c.teacher).status, 404) << "the old audio is gone";
  EXPECT_EQ(call("GET", w.base() + "/records/" + std::to_string(recent) + "/audio", "", c.teacher).status, 200) << "the recent stays";
  bool kept = false;
  const json records = body_of(call("GET", w.base() + "/records", "", c.teacher));
  for (const json& r : records["records"])
    if (r["id"] == w.record) {
      kept = true;
      EXPECT_FALSE(r["has_audio"].get<bool>());
      EXPECT_EQ(r["audio_bytes"], 0);
    }
  EXPECT_TRUE(kept) << "the record itself stays";
}

// A change and its audit entry are one transaction: when the entry cannot be written (here a trigger put on the
// store from outside refuses every insert into the log) the change is not stored and the answer is 500
// audit_failed; once the log takes entries again, the same change is stored with its entry.
TEST_F(RecordsApiTest, AChangeWhoseAuditEntryCannotBeWrittenIsNotStored) {
  const Clinic& c = clinic();
  const World w = make_world(c.teacher, "小审");
  auto db = store::Database::open(server().db());
  ASSERT_TRUE(db) << db.error().message;
  const auto count = [&](const std::string& sql) { return count_in(*db, sql); };
  const std::string child = std::to_string(w.child);
  const std::int64_t records_before = count("SELECT count(*) FROM error_records WHERE child_id = " + child);
  const std::int64_t entries_before = count("SELECT count(*) FROM audit_log");

  ASSERT_TRUE(
      db->exec("CREATE TRIGGER test_refuse_audit BEFORE INSERT ON audit_log BEGIN SELECT RAISE(ABORT, 'refused by the test'); END"));
  const HttpResult made = call("POST", w.base() + "/records", R"({"target":"si4","produced":"shi4"})", c.teacher);
  EXPECT_EQ(made.status, 500) << made.body;
  EXPECT_EQ(body_of(made)["error"], "audit_failed") << made.body;
  const HttpResult erased = call("DELETE", w.base(), "", c.teacher);
  EXPECT_EQ(erased.status, 500) << erased.body;
  const HttpResult drill = call("DELETE", "/api/v1/drills/" + std::to_string(w.free_drill), "", c.teacher);
  EXPECT_EQ(drill.status, 500) << drill.body;
  EXPECT_EQ(count("SELECT count(*) FROM error_records WHERE child_id = " + child), records_before) << "no record without its entry";
  EXPECT_EQ(count("SELECT count(*) FROM children WHERE user_id = " + child), 1) << "the erase was undone, all of it";
  EXPECT_EQ(count("SELECT count(*) FROM record_audio WHERE record_id = " + std::to_string(w.record)), 1);
  EXPECT_EQ(count("SELECT count(*) FROM drills WHERE id = " + std::to_string(w.free_drill)), 1);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log"), entries_before);

  ASSERT_TRUE(db->exec("DROP TRIGGER test_refuse_audit"));
  const HttpResult again = call("POST", w.base() + "/records", R"({"target":"si4","produced":"shi4"})", c.teacher);
  ASSERT_EQ(again.status, 201) << again.body;
  const std::int64_t id = body_of(again)["record"]["id"].get<std::int64_t>();
  EXPECT_EQ(
      count("SELECT count(*) FROM audit_log WHERE action = 'create' AND object_kind = 'record' AND object_id = " + std::to_string(id)), 1);
  EXPECT_EQ(count("SELECT count(*) FROM error_records WHERE child_id = " + child), records_before + 1);
}

TEST_F(RecordsApiTest, RetentionDaysAreValidated) {
  for (const char* bad : {"-1", "36501", "abc", "1.5"}) {
    const CommandOutput r =
        run_command(::fayin::testing::fayin_binary(),
                    {"serve", "--listen", "127.0.0.1:0", "--db", (server().dir() / "unused.db").string(), "--audio-retention-days", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--audio-retention-days"), std::string::npos) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": one line: " << r.err;
  }
  const CommandOutput help = run_command(::fayin::testing::fayin_binary(), {"serve", "--help"});
  EXPECT_NE(help.out.find("--audio-retention-days"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace fayin::testing
