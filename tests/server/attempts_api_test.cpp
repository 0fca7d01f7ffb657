// Spoken attempts (record and compare) on a real `fayin serve` (api/attempt_routes.cpp, docs/records.md): the
// child's upload checked in order (type 415, size 413, the WAV and its length 422, the query 422, the assignment
// 404), each refusal a JSON body naming what is wrong and storing nothing; who reaches which attempt (the child its
// own, its teachers and admin, nobody else); the error record made of one with its audio; the export and erasure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server_process.hpp"
#include "shared_server_calls.hpp"
#include "support/test_bytes.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;

ServerProcess& server() { return shared_server(); }

std::int64_t id_in(const HttpResult& r, const char* key) {
  const json j = body_of(r);
  if (!j.is_object() || !j.contains(key) || !j[key].contains("id")) {
    ADD_FAILURE() << key << ": " << r.status << " " << r.body.substr(0, 300);
    return 0;
  }
  return j[key]["id"].get<std::int64_t>();
}

const StaffSessions& staff() {
  static const StaffSessions s = sign_in_staff_of(server(), "att");
  return s;
}

// A mono 16-bit 16 kHz WAV (support/test_bytes.hpp) of ms milliseconds.
std::string wav_ms(std::size_t ms) { return pcm16_wav(ms * 16); }

// A child of the teacher with an assigned drill (zhī / zī as a pair, then shì alone), signed in on its device.
struct Child {
  std::int64_t id = 0, assignment = 0;
  std::string device;  // the child's session cookie
  std::string base() const { return "/api/v1/children/" + std::to_string(id); }
  std::string upload(const std::string& query = "?item=0") const {
    return "/api/v1/me/assignments/" + std::to_string(assignment) + "/attempts" + query;
  }
};

Child new_child(const std::string& teacher) {
  Child c;
  const json child = {{"pseudonym", "小红"},
                      {"birth_year", 2019},
                      {"hearing", "hearing_aid"},
                      {"consent", {{"given_by", "guardian"}, {"date", "2024-01-15"}}}};
  c.id = id_in(call("POST", "/api/v1/children", child.dump(), teacher), "child");
  const std::string drill = R"({"name":"zh","items":[{"text":"zhi1","pair_with":"zi1"},{"text":"shi4"}]})";
  const std::int64_t drill_id = id_in(call("POST", "/api/v1/drills", drill, teacher), "drill");
  c.assignment = id_in(call("POST", c.base() + "/assignments", json{{"drill_id", drill_id}, {"due_date", "2099-12-31"}}.dump(), teacher),
                       "assignment");
  const HttpResult code = call("POST", c.base() + "/codes", "", teacher);
  EXPECT_EQ(code.status, 201) << code.body;
  const HttpResult in = call("POST", "/api/v1/session/child", json{{"code", body_of(code)["code"]}}.dump());
  EXPECT_EQ(in.status, 201) << in.body;
  const std::string set = in.header("Set-Cookie");
  c.device = set.substr(0, set.find(';'));
  return c;
}

std::size_t attempts_of(const Child& c) {
  const HttpResult r = call("GET", c.base() + "/attempts", "", staff().admin);
  EXPECT_EQ(r.status, 200) << r.body;
  return body_of(r)["attempts"].size();
}

class AttemptsApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server().started()) << server().output();
    ASSERT_FALSE(staff().teacher.empty());
  }
};

struct Refusal {
  std::string body;
  std::string content_type;
  std::string query;
  int status;
  std::string error;  // the answer's "error"
  std::string names;  // a part of its "detail"
};

TEST_F(AttemptsApiTest, BadUploadsAreRefusedInOrderWithAJsonBodyNamingTheProblemAndStoreNothing) {
  const Child c = new_child(staff().teacher);
  std::string big = pcm16_wav((1'000'001 - 44) / 2);
  big.resize(1'000'001, '\0');  // one byte over, and not a WAV either: the size is said first
  std::string trailing = wav_ms(500) + "xx";
  std::string bad_rate = wav_ms(500);  // 96000 Hz: the rate's little-endian bytes 00 77 01 00
  bad_rate[24] = '\x00';
  bad_rate[25] = '\x77';
  bad_rate[26] = '\x01';
  const std::vector<Refusal> cases = {
      {wav_ms(500), "application/octet-stream", "?item=0", 415, "unsupported_media_type", "audio/wav"},
      {wav_ms(500), "audio/webm", "?item=0", 415, "unsupported_media_type", "audio/webm"},
      {"not a wav", "", "?item=0", 415, "unsupported_media_type", "audio/wav"},
      {big, "audio/wav", "?item=0", 413, "audio_too_large", "1000000"},
      {"this is text, not a RIFF file at all", "audio/wav", "?item=0", 422, "invalid_request", "audio: "},
      {"RIFF", "audio/wav", "?item=0", 422, "invalid_request", "audio: "},
      {trailing, "audio/wav", "?item=0", 422, "invalid_request", "audio: "},
      {bad_rate, "audio/wav", "?item=0", 422, "invalid_request", "96000 Hz"},
      {wav_ms(150), "audio/wav", "?item=0", 422, "invalid_request", "audio: 0.15 s long; an attempt is 0.20-10.00 s"},
      {wav_ms(12'000), "audio/wav", "?item=0", 422, "invalid_request", "audio: 12.00 s long; an attempt is 0.20-10.00 s"},
      {wav_ms(500), "audio/wav", "", 422, "invalid_request", "item: the query parameter is required"},
      {wav_ms(500), "audio/wav", "?item=x", 422, "invalid_request", "item: 'x' is not an integer 0-99"},
      {wav_ms(500), "audio/wav", "?item=-1", 422, "invalid_request", "item: '-1' is not an integer 0-99"},
      {wav_ms(500), "audio/wav", "?item=2", 422, "invalid_request", "item: 2 is not 0-1 (the drill's items)"},
      {wav_ms(500), "audio/wav", "?item=1&which=1", 422, "invalid_request", "which: item 1 is a single text, not a pair"},
      {wav_ms(500), "audio/wav", "?item=0&which=2", 422, "invalid_request", "which: '2' is not an integer 0-1"},
  };
  for (const Refusal& r : cases) {
    const HttpResult got = call("POST", c.upload(r.query), r.body, c.device, r.content_type);
    const std::string what = r.content_type + " " + r.query + " " + std::to_string(r.body.size()) + " bytes";
    EXPECT_EQ(got.status, r.status) << what << ": " << got.body;
    EXPECT_EQ(got.content_type, "application/json") << what;
    const json j = body_of(got);
    ASSERT_TRUE(j.is_object() && j.contains("error") && j.contains("detail")) << what << ": " << got.body;
    EXPECT_EQ(j["error"], r.error) << what;
    EXPECT_NE(j["detail"].get<std::string>().find(r.names), std::string::npos) << what << ": '" << r.names << "' in " << got.body;
  }
  EXPECT_EQ(attempts_of(c), 0u) << "no refusal stored anything";

  // The bounds themselves are taken, as is another spelling of the type.
  EXPECT_EQ(call("POST", c.upload(), wav_ms(200), c.device, "audio/wav").status, 201);
  EXPECT_EQ(call("POST", c.upload("?item=0&which=1"), wav_ms(10'000), c.device, "audio/x-wav; codecs=1").status, 201);
  EXPECT_EQ(attempts_of(c), 2u);
}

TEST_F(AttemptsApiTest, OnlyTheChildsOwnDeviceAndItsTeachersReachItsAttempts) {
  const Child c = new_child(staff().teacher);
  const Child other = new_child(staff().other_teacher);  // another teacher's child, on another device
  const std::string wav = wav_ms(640);
  const HttpResult made = call("POST", c.upload(), wav, c.device, "audio/wav");
  ASSERT_EQ(made.status, 201) << made.body;
  const json attempt = body_of(made)["attempt"];
  EXPECT_EQ(attempt["text"], "zhi1");
  EXPECT_EQ(attempt["item"], 0);
  EXPECT_EQ(attempt["duration_ms"], 640);
  EXPECT_EQ(attempt["bytes"], wav.size());
  EXPECT_EQ(attempt["assignment_id"], c.assignment);
  EXPECT_TRUE(attempt["record_id"].is_null());
  const std::string id = std::to_string(attempt["id"].get<std::int64_t>());
  EXPECT_EQ(made.header("Location"), "/api/v1/me/attempts/" + id + "/audio");
  EXPECT_EQ(made.header("Cache-Control"), "no-store");

  // The child plays its own back.
  const HttpResult own = call("GET", "/api/v1/me/attempts/" + id + "/audio", "", c.device);
  EXPECT_EQ(own.status, 200);
  EXPECT_EQ(own.content_type, "audio/wav");
  EXPECT_EQ(own.body, wav);
  EXPECT_EQ(own.header("Cache-Control"), "no-store");
  // Foreign access: another child's device, its assignment, and staff and signed-out callers on the child's routes.
  EXPECT_EQ(call("GET", "/api/v1/me/attempts/" + id + "/audio", "", other.device).status, 404);
  EXPECT_EQ(call("POST", c.upload(), wav, other.device, "audio/wav").status, 404) << "another child's assignment";
  EXPECT_EQ(call("GET", "/api/v1/me/attempts/" + id + "/audio", "", staff().teacher).status, 403);
  EXPECT_EQ(call("POST", c.upload(), wav, staff().teacher, "audio/wav").status, 403);
  EXPECT_EQ(call("GET", "/api/v1/me/attempts/" + id + "/audio").status, 401);
  EXPECT_EQ(call("POST", c.upload(), wav, "", "audio/wav").status, 401);

  // Staff: admin and the own teacher yes; another teacher 404 (as for no such child); rater and children 403.
  const std::string list = c.base() + "/attempts";
  const std::string audio = c.base() + "/attempts/" + id + "/audio";
  for (const std::string* who : {&staff().admin, &staff().teacher}) {
    const HttpResult l = call("GET", list, "", *who);
    ASSERT_EQ(l.status, 200) << l.body;
    ASSERT_EQ(body_of(l)["attempts"].size(), 1u);
    EXPECT_EQ(body_of(l)["attempts"][0]["id"], attempt["id"]);
    const HttpResult a = call("GET", audio, "", *who);
    EXPECT_EQ(a.status, 200);
    EXPECT_EQ(a.body, wav);
  }
  for (const std::string& path : {list, audio, c.base() + "/attempts/" + id + "/record"}) {
    const std::string method = path.ends_with("/record") ? "POST" : "GET";
    const std::string body = method == "POST" ? R"({"produced":"zi1"})" : "";
    EXPECT_EQ(call(method, path, body, staff().other_teacher).status, 404) << path;
    EXPECT_EQ(call(method, path, body, staff().rater).status, 403) << path;
    EXPECT_EQ(call(method, path, body, c.device).status, 403) << path;
    EXPECT_EQ(call(method, path, body).status, 401) << path;
  }
  // An attempt of one child named under another child's path is not there.
  EXPECT_EQ(call("GET", other.base() + "/attempts/" + id + "/audio", "", staff().admin).status, 404);
  EXPECT_EQ(call("DELETE", c.base() + "/attempts/" + id, "", staff().other_teacher).status, 404);
  EXPECT_EQ(attempts_of(c), 1u);
}

// The child takes back its own attempt (DELETE /me/attempts/{id}): gone with its audio, audited as the child's
// delete; another child's device gets 404 and staff 403 there; once an error record was made of an attempt it stays
// (409 attempt_reviewed, with a JSON body) and so does the record.
TEST_F(AttemptsApiTest, TheChildTakesBackItsOwnAttemptUntilARecordIsMadeOfIt) {
  const Child c = new_child(staff().teacher);
  const Child other = new_child(staff().teacher);
  const std::int64_t first = id_in(call("POST", c.upload(), wav_ms(500), c.device, "audio/wav"), "attempt");
  const std::string mine = "/api/v1/me/attempts/" + std::to_string(first);
  EXPECT_EQ(call("DELETE", mine, "", other.device).status, 404) << "another child's attempt is not there for it";
  EXPECT_EQ(call("DELETE", mine, "", staff().teacher).status, 403) << "staff delete on the child's page";
  EXPECT_EQ(call("DELETE", mine).status, 401);
  EXPECT_EQ(call("DELETE", "/api/v1/me/attempts/x", "", c.device).status, 404);
  EXPECT_EQ(attempts_of(c), 1u) << "refusals delete nothing";
  EXPECT_EQ(call("DELETE", mine, "", c.device).status, 204);
  EXPECT_EQ(attempts_of(c), 0u);
  EXPECT_EQ(call("GET", mine + "/audio", "", c.device).status, 404);
  EXPECT_EQ(call("DELETE", mine, "", c.device).status, 404) << "once";
  const json log = body_of(call("GET", "/api/v1/audit?action=delete&limit=50", "", staff().admin))["entries"];
  const bool audited = std::any_of(log.begin(), log.end(), [&](const json& e) {
    return e["object_kind"] == "attempt" && e["object_id"] == first && e["actor_user_id"] == c.id;
  });
  EXPECT_TRUE(audited) << log.dump().substr(0, 600);

  const std::int64_t second = id_in(call("POST", c.upload(), wav_ms(500), c.device, "audio/wav"), "attempt");
  const HttpResult made =
      call("POST", c.base() + "/attempts/" + std::to_string(second) + "/record", R"({"produced":"zi1"})", staff().teacher);
  ASSERT_EQ(made.status, 201) << made.body;
  const HttpResult kept = call("DELETE", "/api/v1/me/attempts/" + std::to_string(second), "", c.device);
  EXPECT_EQ(kept.status, 409) << kept.body;
  EXPECT_EQ(body_of(kept)["error"], "attempt_reviewed") << kept.body;
  EXPECT_EQ(attempts_of(c), 1u);
  EXPECT_EQ(body_of(call("GET", c.base() + "/records", "", staff().teacher))["records"].size(), 1u);
}

TEST_F(AttemptsApiTest, TheTeacherMakesAnErrorRecordOfAnAttemptInOneStep) {
  const Child c = new_child(staff().teacher);
  const std::string wav = wav_ms(900);
  const std::int64_t id = id_in(call("POST", c.upload("?item=0&which=1"), wav, c.device, "audio/wav"), "attempt");
  const std::string record = c.base() + "/attempts/" + std::to_string(id) + "/record";
  EXPECT_EQ(call("POST", record, R"({"produced":"zi1 zi1"})", staff().teacher).status, 422);
  EXPECT_EQ(call("POST", record, R"({"note":"x"})", staff().teacher).status, 422);
  EXPECT_EQ(call("POST", record, R"({"produced":"zhi1","kinds":[]})", staff().teacher).status, 422);
  EXPECT_EQ(body_of(call("GET", c.base() + "/records", "", staff().teacher))["records"].size(), 0u) << "refusals store no record";

  const HttpResult made = call("POST", record, R"({"produced":"zhi1","note":"zī said as zhī"})", staff().teacher);
  ASSERT_EQ(made.status, 201) << made.body;
  const json r = body_of(made)["record"];
  EXPECT_EQ(r["target"], "zi1") << "which=1: the text the item is paired with";
  EXPECT_EQ(r["produced"], "zhi1");
  EXPECT_EQ(r["kinds"], json::array({"retroflex"}));
  EXPECT_TRUE(r["has_audio"].get<bool>());
  EXPECT_EQ(body_of(made)["attempt"]["record_id"], r["id"]);
  const HttpResult audio =
      call("GET", c.base() + "/records/" + std::to_string(r["id"].get<std::int64_t>()) + "/audio", "", staff().teacher);
  EXPECT_EQ(audio.body, wav) << "the record's audio is the attempt's";
  EXPECT_EQ(call("POST", record, R"({"produced":"zi1"})", staff().teacher).status, 409) << "one record per attempt";

  // The printable report lists it with what was heard, and audits the attempt it shows.
  const HttpResult report = call("GET", c.base() + "/report.html", "", staff().teacher);
  ASSERT_EQ(report.status, 200) << report.body.substr(0, 300);
  const std::string listed = report.body.substr(report.body.find(R"(<section class="attempts">)"));
  EXPECT_NE(
      listed.find(
          R"(<td><span lang="zh-Latn-pinyin">zī</span></td><td class="num">0.9 s</td><td><span lang="zh-Latn-pinyin">zhī</span></td>)"),
      std::string::npos)
      << listed.substr(0, 800);
  const json reads = body_of(call("GET", "/api/v1/audit?action=read&limit=20", "", staff().admin))["entries"];
  EXPECT_TRUE(std::any_of(reads.begin(), reads.end(), [&](const json& e) { return e["object_kind"] == "attempt" && e["object_id"] == id; }))
      << reads.dump().substr(0, 600);

  // The export holds the attempt with its audio; erasing the child takes it.
  const HttpResult exported = call("GET", c.base() + "/export", "", staff().admin);
  ASSERT_EQ(exported.status, 200);
  const json e = body_of(exported);
  ASSERT_EQ(e["attempts"].size(), 1u);
  EXPECT_EQ(e["attempts"][0]["text"], "zi1");
  EXPECT_EQ(base64_decode(e["attempts"][0]["audio"].get<std::string>()), wav) << "the WAV, as base64";
  EXPECT_EQ(call("DELETE", c.base(), "", staff().teacher).status, 204);
  EXPECT_EQ(call("GET", c.base() + "/attempts", "", staff().admin).status, 404);
  EXPECT_EQ(call("GET", "/api/v1/me/attempts/" + std::to_string(id) + "/audio", "", c.device).status, 401) << "its device is signed out";
}

}  // namespace
}  // namespace fayin::testing
