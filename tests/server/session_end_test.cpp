// What outlives a sign-in on a real `fayin serve` (docs/accounts.md "Sessions"): a frame stream is checked again
// after its handshake, as the rooms' live channel is, and closes with 4403 within seconds of its session ending
// (signed out, the user disabled, a new sign-in over it in the same browser); a room closes when its child is
// erased or its teacher disabled. The checks run every 2 s by default (--room-session-check-seconds).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "server_process.hpp"
#include "ws_viewer.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The default check interval and what a loaded CI machine may add to it.
constexpr auto kCloseWithin = std::chrono::seconds(5);

ServerProcess& server() {
  static ServerProcess s;
  return s;
}

HttpResult call(const std::string& method, const std::string& target, const json& body, const std::string& cookie) {
  return http_request(server().port(), method, target, body.is_null() ? "" : body.dump(), "application/json",
                      cookie.empty() ? Headers{} : session_headers(cookie));
}

json body_of(const HttpResult& r) { return json::parse(r.body, nullptr, false); }

std::int64_t user_id_of(const std::string& cookie) {
  const HttpResult r = call("GET", "/api/v1/session", nullptr, cookie);
  EXPECT_EQ(r.status, 200) << r.body;
  return body_of(r)["user"]["id"].get<std::int64_t>();
}

// Reads until the connection closes; the close code and how long it took.
std::pair<std::uint16_t, Clock::duration> until_closed(Viewer& viewer) {
  const auto started = Clock::now();
  bool binary = false;
  boost::beast::error_code ec;
  while (!ec) viewer.read(binary, ec, std::chrono::seconds(15));
  const auto took = Clock::now() - started;
  std::printf("closed with %d after %lld ms\n", static_cast<int>(viewer.ws().reason().code),
              static_cast<long long>(std::chrono::duration_cast<std::chrono::milliseconds>(took).count()));
  return {static_cast<std::uint16_t>(viewer.ws().reason().code), took};
}

// The stream closes as one whose session ended, within kCloseWithin.
void expect_session_ended(Viewer& viewer) {
  const auto [code, took] = until_closed(viewer);
  EXPECT_EQ(code, 4403);
  EXPECT_LT(took, kCloseWithin);
  EXPECT_FALSE(viewer.ws().reason().reason.empty());
}

// The room's live channel is told `closed` within kCloseWithin.
void expect_room_closed(Viewer& member) {
  const auto started = Clock::now();
  json m;
  do m = member.read_text();
  while (m["type"] != "closed" && m["type"] != "read_error");
  EXPECT_EQ(m["type"], "closed") << m.dump();
  EXPECT_LT(Clock::now() - started, kCloseWithin);
}

std::int64_t add_child(const std::string& teacher, const std::string& pseudonym) {
  const HttpResult r = call("POST", "/api/v1/children",
                            {{"pseudonym", pseudonym},
                             {"birth_year", 2019},
                             {"hearing", "none"},
                             {"consent", {{"given_by", "guardian"}, {"date", "2024-02-01"}}}},
                            teacher);
  EXPECT_EQ(r.status, 201) << r.body;
  return body_of(r)["child"]["id"].get<std::int64_t>();
}

std::int64_t open_room(const std::string& teacher, std::int64_t child) {
  const HttpResult r = call("POST", "/api/v1/rooms", {{"child", child}}, teacher);
  EXPECT_EQ(r.status, 201) << r.body;
  return body_of(r)["room"]["id"].get<std::int64_t>();
}

std::string live_path(std::int64_t room) { return "/api/v1/rooms/live?room=" + std::to_string(room); }

class SessionEnd : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(server().started()) << server().output(); }
};

TEST_F(SessionEnd, SigningOutClosesTheFrameStreamWith4403WithinSeconds) {
  const std::string teacher = sign_in_staff(server(), "teacher", "end.signout");
  Viewer viewer(server().port(), teacher);
  ASSERT_EQ(call("DELETE", "/api/v1/session", nullptr, teacher).status, 204);
  expect_session_ended(viewer);
}

TEST_F(SessionEnd, DisablingTheUserClosesTheirFrameStream) {
  const std::string admin = sign_in_staff(server(), "admin", "end.admin1");
  const std::string teacher = sign_in_staff(server(), "teacher", "end.disabled");
  Viewer viewer(server().port(), teacher);
  ASSERT_EQ(call("PATCH", "/api/v1/users/" + std::to_string(user_id_of(teacher)), {{"disabled", true}}, admin).status, 200);
  expect_session_ended(viewer);
}

TEST_F(SessionEnd, ASignInOverASessionRevokesItAndClosesItsStream) {
  const std::string first = sign_in_staff(server(), "teacher", "end.again");
  Viewer viewer(server().port(), first);
  const HttpResult again = call("POST", "/api/v1/session", {{"name", "end.again"}, {"password", kTestPassword}}, first);
  ASSERT_EQ(again.status, 201) << again.body;
  const std::string second = again.header("Set-Cookie").substr(0, again.header("Set-Cookie").find(';'));
  ASSERT_NE(second, first);
  EXPECT_EQ(call("GET", "/api/v1/session", nullptr, first).status, 401) << "the replaced session still works";
  EXPECT_EQ(call("GET", "/api/v1/session", nullptr, second).status, 200);
  expect_session_ended(viewer);
}

TEST_F(SessionEnd, AStreamWhoseSessionLivesStaysOpen) {
  const std::string teacher = sign_in_staff(server(), "teacher", "end.stays");
  Viewer viewer(server().port(), teacher);
  bool binary = false;
  boost::beast::error_code ec;
  viewer.read(binary, ec, std::chrono::milliseconds(4500));  // two checks pass; nothing is sent to a viewer that plays nothing
  EXPECT_EQ(ec, boost::asio::error::timed_out) << ec.message();
}

TEST_F(SessionEnd, ARoomClosesWhenItsChildIsErased) {
  const std::string teacher = sign_in_staff(server(), "teacher", "end.erase");
  const std::int64_t child = add_child(teacher, "erased");
  Viewer owner(server().port(), teacher, 0, live_path(open_room(teacher, child)));
  ASSERT_EQ(owner.read_text()["type"], "welcome");
  ASSERT_EQ(call("DELETE", "/api/v1/children/" + std::to_string(child), nullptr, teacher).status, 204);
  expect_room_closed(owner);
  EXPECT_TRUE(body_of(call("GET", "/api/v1/rooms", nullptr, teacher))["rooms"].empty());
}

TEST_F(SessionEnd, ARoomClosesWhenItsTeacherIsDisabled) {
  const std::string admin = sign_in_staff(server(), "admin", "end.admin2");
  const std::string teacher = sign_in_staff(server(), "teacher", "end.removed");
  const std::int64_t room = open_room(teacher, add_child(teacher, "left"));
  Viewer watcher(server().port(), admin, 0, live_path(room));  // an admin may follow any room
  ASSERT_EQ(watcher.read_text()["type"], "welcome");
  ASSERT_EQ(call("PATCH", "/api/v1/users/" + std::to_string(user_id_of(teacher)), {{"disabled", true}}, admin).status, 200);
  expect_room_closed(watcher);
}

// Sessions and child codes are stored as hashes keyed with <db>.key (mode 0600, made at the first start): a
// restart with the same key keeps a session; a store started with a new key (the file lost, or a store from before
// keyed hashes) has every session and code deleted, since their hashes can no longer be verified.
TEST(TokenKey, TheServerKeysItsHashesWithAFileBesideTheStoreAndANewKeyEndsOldSessions) {
  ServerProcess first;
  ASSERT_TRUE(first.started()) << first.output();
  std::filesystem::path key = first.db();
  key += ".key";
  struct stat st {};
  ASSERT_EQ(::stat(key.c_str(), &st), 0) << key;
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const std::string teacher = sign_in_staff(first, "teacher", "key.teacher");
  const auto signed_in = [&teacher](const ServerProcess& s) {
    return http_request(s.port(), "GET", "/api/v1/session", "", "application/json", session_headers(teacher)).status;
  };
  ASSERT_EQ(signed_in(first), 200);
  first.stop();
  {
    ServerProcess same({}, first.db());
    ASSERT_TRUE(same.started()) << same.output();
    EXPECT_EQ(signed_in(same), 200) << "the same key verifies the stored hash";
  }
  std::filesystem::remove(key);
  ServerProcess fresh({}, first.db());
  ASSERT_TRUE(fresh.started()) << fresh.output();
  EXPECT_EQ(signed_in(fresh), 401) << "a hash of another key must not be trusted";
  EXPECT_NE(fresh.log().find("level=warning event=token_key_created"), std::string::npos) << fresh.log();
  EXPECT_TRUE(std::filesystem::exists(key));
}

}  // namespace
}  // namespace fayin::testing
