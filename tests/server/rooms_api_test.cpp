// Tele-rehab rooms on a real `fayin serve` (api/room_routes.cpp, rooms/, docs/rooms.md) with real WebSocket
// clients: who may open and see a room, invites and joins (the session cookie they set), the live channel's
// welcome, the teacher's control reaching every follower with the same seq and anchor, a follower's control
// refused, chat and presence, revocation, the teacher leaving or dropping, the idle close, shutdown and the audit.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server_process.hpp"
#include "support/run_command.hpp"
#include "ws_viewer.hpp"

namespace fayin::testing {
namespace {

using nlohmann::json;
namespace websocket = boost::beast::websocket;

// The owner's grace is short so that a test can wait it out; rooms never go idle here (the default 30 min).
ServerProcess& server() {
  static ServerProcess s({"--room-owner-grace-seconds", "2"});
  return s;
}

HttpResult call(const std::string& method, const std::string& target, const std::string& body = "", const std::string& cookie = "") {
  return http_request(server().port(), method, target, body, "application/json", cookie.empty() ? Headers{} : session_headers(cookie));
}

json body_of(const HttpResult& r) { return json::parse(r.body, nullptr, false); }

const StaffSessions& staff() {
  static const StaffSessions s = sign_in_staff_of(server(), "room");
  return s;
}

std::int64_t new_child(const std::string& teacher, const std::string& pseudonym = "小明") {
  const HttpResult r = call("POST", "/api/v1/children",
                            json{{"pseudonym", pseudonym},
                                 {"birth_year", 2018},
                                 {"hearing", "cochlear_implant"},
                                 {"consent", {{"given_by", "parent"}, {"date", "2024-01-15"}}}}
                                .dump(),
                            teacher);
  EXPECT_EQ(r.status, 201) << r.body;
  return body_of(r)["child"]["id"].get<std::int64_t>();
}

std::int64_t open_room(const std::string& teacher, std::int64_t child) {
  const HttpResult r = call("POST", "/api/v1/rooms", json{{"child", child}}.dump(), teacher);
  EXPECT_EQ(r.status, 201) << r.body;
  return body_of(r)["room"]["id"].get<std::int64_t>();
}

std::string room_path(std::int64_t room) { return "/api/v1/rooms/" + std::to_string(room); }
std::string live_path(std::int64_t room) { return "/api/v1/rooms/live?room=" + std::to_string(room); }

struct Invite {
  std::int64_t id = 0;
  std::string token;
};

Invite invite(const std::string& teacher, std::int64_t room, const std::string& as) {
  const HttpResult r = call("POST", room_path(room) + "/invites", json{{"as", as}}.dump(), teacher);
  EXPECT_EQ(r.status, 201) << r.body;
  const json j = body_of(r);
  EXPECT_EQ(j["link"], "/room.html#invite=" + j["token"].get<std::string>());
  return {j["invite"]["id"].get<std::int64_t>(), j["token"].get<std::string>()};
}

// POST /rooms/join: the session cookie ("name=value") it set, empty when refused.
std::string join(const std::string& token, HttpResult* answer = nullptr) {
  const HttpResult r = http_request(server().port(), "POST", "/api/v1/rooms/join", json{{"token", token}}.dump());
  if (answer) *answer = r;
  const std::string set = r.header("Set-Cookie");
  if (r.status != 200 || set.empty()) return "";
  return set.substr(0, set.find(';'));
}

// A member's live channel; next() skips the message types a test does not look at.
class Member {
 public:
  Member(const std::string& cookie, std::int64_t room) : v_(server().port(), cookie, 0, live_path(room)) {}
  void send(const json& j) { v_.send(j); }
  // The next message of type (others skipped), or {"type":"read_error"} once the channel closed or 20 s passed.
  json next(const std::string& type) {
    for (int i = 0; i < 1000; ++i) {
      json m = v_.read_text();
      if (m["type"] == type || m["type"] == "read_error") return m;
    }
    return {{"type", "read_error"}, {"detail", "1000 messages without a " + type}};
  }
  // The next presence message in which pred holds.
  json presence_until(const std::function<bool(const json&)>& pred) {
    for (int i = 0; i < 100; ++i) {
      json m = next("presence");
      if (m["type"] != "presence" || pred(m["members"])) return m;
    }
    return {{"type", "read_error"}};
  }
  std::uint16_t close_code() { return static_cast<std::uint16_t>(v_.ws().reason().code); }
  Viewer& viewer() { return v_; }

 private:
  Viewer v_;
};

// The status line of a raw WebSocket handshake to target with cookie ("" for none): 101, or the refusal's.
int handshake_status(unsigned short port, const std::string& cookie, const std::string& target) {
  std::string request = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                        "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
                        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nOrigin: http://127.0.0.1:" +
                        std::to_string(port) + "\r\n";
  if (!cookie.empty()) request += "Cookie: " + cookie + "\r\n";
  const std::string answer = raw_exchange(port, request + "\r\n", 2000);
  if (!answer.starts_with("HTTP/1.1 ") || answer.size() < 12) return 0;
  return std::stoi(answer.substr(9, 3));
}

class RoomsApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server().started()) << server().output();
    ASSERT_FALSE(staff().admin.empty());
  }
};

TEST_F(RoomsApiTest, ATeacherOpensRoomsForTheirOwnChildrenOnly) {
  const std::int64_t child = new_child(staff().teacher);
  EXPECT_EQ(call("POST", "/api/v1/rooms", json{{"child", child}}.dump(), staff().other_teacher).status, 404);
  EXPECT_EQ(call("POST", "/api/v1/rooms", json{{"child", 999999}}.dump(), staff().teacher).status, 404);
  EXPECT_EQ(call("POST", "/api/v1/rooms", json{{"child", child}}.dump(), staff().rater).status, 403);
  EXPECT_EQ(call("POST", "/api/v1/rooms", json{{"child", child}}.dump()).status, 401);
  for (const std::string bad : {R"({"child":"1"})", R"({})", R"({"child":1,"x":2})", R"([1])", R"({"child":-3})"}) {
    const HttpResult r = call("POST", "/api/v1/rooms", bad, staff().teacher);
    EXPECT_EQ(r.status, 422) << bad << " " << r.body;
  }
  const std::int64_t room = open_room(staff().teacher, child);
  // The owner's page stays connected, or the fixture's 2 s owner grace would close the room before this test's
  // last steps on a slow run.
  Member teacher(staff().teacher, room);
  EXPECT_EQ(teacher.next("welcome")["type"], "welcome");
  const json mine = body_of(call("GET", room_path(room), "", staff().teacher))["room"];
  EXPECT_EQ(mine["child"]["id"], child);
  EXPECT_EQ(mine["child"]["pseudonym"], "小明");
  EXPECT_EQ(mine["owner"]["name"], "room.teacher");
  EXPECT_TRUE(mine["invites"].is_array());
  EXPECT_EQ(call("GET", room_path(room), "", staff().other_teacher).status, 404);
  EXPECT_EQ(call("DELETE", room_path(room), "", staff().other_teacher).status, 404);
  EXPECT_EQ(call("POST", room_path(room) + "/invites", R"({"as":"child"})", staff().other_teacher).status, 404);
  EXPECT_EQ(call("POST", room_path(room) + "/invites", R"({"as":"uncle"})", staff().teacher).status, 422);
  EXPECT_EQ(call("GET", room_path(room), "", staff().admin).status, 200);
  bool listed = false;
  const json rooms = body_of(call("GET", "/api/v1/rooms", "", staff().teacher));
  for (const json& r : rooms["rooms"]) listed = listed || r["id"] == room;
  EXPECT_TRUE(listed);
  EXPECT_TRUE(body_of(call("GET", "/api/v1/rooms", "", staff().other_teacher))["rooms"].empty());
  // Anyone else's live channel is refused after the handshake (4403), an unknown room with 4404.
  Member stranger(staff().other_teacher, room);
  EXPECT_EQ(stranger.next("welcome")["type"], "read_error");
  EXPECT_EQ(stranger.close_code(), 4403);
  Member lost(staff().teacher, room + 1000000);
  EXPECT_EQ(lost.next("welcome")["type"], "read_error");
  EXPECT_EQ(lost.close_code(), 4404);
  EXPECT_EQ(handshake_status(server().port(), "", live_path(room)), 401);  // no session: 401 before the upgrade
  EXPECT_THROW(Member(std::string(), room), boost::system::system_error);
  EXPECT_EQ(call("DELETE", room_path(room), "", staff().teacher).status, 204);
  EXPECT_EQ(call("GET", room_path(room), "", staff().teacher).status, 404);
}

TEST_F(RoomsApiTest, FollowersSeeTheTeachersStateChatAndPresence) {
  const std::int64_t child = new_child(staff().teacher, "小红");
  const std::int64_t room = open_room(staff().teacher, child);
  Member teacher(staff().teacher, room);
  const json tw = teacher.next("welcome");
  ASSERT_EQ(tw["type"], "welcome") << tw.dump();
  EXPECT_EQ(tw["you"]["as"], "teacher");
  const Invite for_child = invite(staff().teacher, room, "child");
  const Invite for_parent = invite(staff().teacher, room, "parent");

  HttpResult joined;
  const std::string child_cookie = join(for_child.token, &joined);
  ASSERT_FALSE(child_cookie.empty()) << joined.status << " " << joined.body;
  EXPECT_EQ(body_of(joined)["as"], "child");
  EXPECT_EQ(body_of(joined)["room"]["id"], room);
  EXPECT_FALSE(body_of(joined)["room"].contains("invites"));
  const std::string set = joined.header("Set-Cookie");
  for (const char* attribute : {"__Host-fayin_session=", "Path=/", "HttpOnly", "Secure", "SameSite=Strict", "Max-Age="})
    EXPECT_NE(set.find(attribute), std::string::npos) << set;
  EXPECT_EQ(body_of(call("GET", "/api/v1/session", "", child_cookie))["user"]["role"], "child");
  EXPECT_EQ(call("GET", room_path(room), "", child_cookie).status, 200);
  EXPECT_FALSE(body_of(call("GET", room_path(room), "", child_cookie))["room"].contains("invites"));
  EXPECT_EQ(call("GET", "/api/v1/rooms", "", child_cookie).status, 403);

  // The teacher's chat before anyone joins comes with the welcome.
  teacher.send({{"type", "chat"}, {"text", "欢迎"}});
  EXPECT_EQ(teacher.next("chat")["text"], "欢迎");
  Member kid(child_cookie, room);
  const json kw = kid.next("welcome");
  ASSERT_EQ(kw["type"], "welcome") << kw.dump();
  EXPECT_EQ(kw["you"]["as"], "child");
  EXPECT_EQ(kw["you"]["name"], "小红");
  EXPECT_EQ(kw["state"]["seq"], 0);
  ASSERT_EQ(kw["chat"].size(), 1u);
  EXPECT_EQ(kw["chat"][0]["text"], "欢迎");
  EXPECT_EQ(kw["members"].size(), 2u);
  EXPECT_TRUE(kw["server_ms"].is_number_integer());

  // The teacher's control reaches both with the same seq and anchor.
  teacher.send(
      {{"type", "control"}, {"action", "load"}, {"clips", {{{"id", "00aa11bb22cc33dd"}, {"text", "zhi1"}, {"frames", 60}, {"fps", 60}}}}});
  teacher.send({{"type", "control"}, {"action", "play"}, {"speed", 0.25}, {"loop", true}});
  teacher.send({{"type", "control"}, {"action", "view"}, {"view", "side"}});
  json ts, ks;
  for (int i = 0; i < 3; ++i) {
    ts = teacher.next("state");
    ks = kid.next("state");
    ASSERT_EQ(ts["type"], "state") << ts.dump();
    EXPECT_EQ(ks["state"], ts["state"]);
  }
  EXPECT_EQ(ts["state"]["seq"], 3);
  EXPECT_EQ(ts["state"]["playing"], true);
  EXPECT_EQ(ts["state"]["view"], "side");
  EXPECT_DOUBLE_EQ(ts["state"]["speed"].get<double>(), 0.25);

  // A follower's control is answered not_owner and changes nothing: the next state the teacher makes is seq 4.
  kid.send({{"type", "control"}, {"action", "pause"}});
  const json refused = kid.next("error");
  EXPECT_EQ(refused["error"], "not_owner") << refused.dump();
  teacher.send({{"type", "control"}, {"action", "parts"}, {"parts", {{"tongue", false}}}});
  EXPECT_EQ(kid.next("state")["state"]["seq"], 4);
  EXPECT_EQ(teacher.next("state")["state"]["playing"], true);

  // Ping and pong: the server's clock.
  kid.send({{"type", "ping"}, {"t", 42}});
  const json pong = kid.next("pong");
  EXPECT_EQ(pong["t"], 42);
  EXPECT_GE(pong["server_ms"].get<std::int64_t>(), ts["server_ms"].get<std::int64_t>());

  // A late joiner (the parent) starts from the current state; presence shows three connected members.
  const std::string parent_cookie = join(for_parent.token);
  ASSERT_FALSE(parent_cookie.empty());
  Member parent(parent_cookie, room);
  const json pw = parent.next("welcome");
  EXPECT_EQ(pw["state"]["seq"], 4);
  EXPECT_EQ(pw["state"]["anchor_ms"], ts["state"]["anchor_ms"]);
  EXPECT_EQ(pw["you"]["as"], "parent");
  const auto all_connected = [](const json& members) {
    int n = 0;
    for (const json& m : members) n += m["connected"].get<bool>() ? 1 : 0;
    return n == 3;
  };
  EXPECT_EQ(teacher.presence_until(all_connected)["type"], "presence");

  // Chat reaches everyone, with who said it.
  kid.send({{"type", "chat"}, {"text", "老师好"}});
  for (Member* m : {&teacher, &kid, &parent}) {
    const json c = m->next("chat");
    EXPECT_EQ(c["text"], "老师好");
    EXPECT_EQ(c["from"]["as"], "child");
  }
  kid.send({{"type", "report"}, {"frame", 17}});
  const json reported = teacher.presence_until([](const json& members) {
    for (const json& m : members)
      if (m["as"] == "child" && m["frame"] == 17) return true;
    return false;
  });
  EXPECT_EQ(reported["type"], "presence");
  EXPECT_EQ(call("DELETE", room_path(room), "", staff().teacher).status, 204);
  EXPECT_EQ(parent.next("closed")["reason"], "closed");
}

TEST_F(RoomsApiTest, RevokingAnInviteClosesItsMemberAndSignsItsSessionOut) {
  const std::int64_t room = open_room(staff().teacher, new_child(staff().teacher));
  Member teacher(staff().teacher, room);
  const Invite link = invite(staff().teacher, room, "child");
  const std::string cookie = join(link.token);
  ASSERT_FALSE(cookie.empty());
  Member kid(cookie, room);
  ASSERT_EQ(kid.next("welcome")["type"], "welcome");
  const json listed = body_of(call("GET", room_path(room), "", staff().teacher))["room"]["invites"];
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0]["joined"], true);
  EXPECT_EQ(call("DELETE", room_path(room) + "/invites/" + std::to_string(link.id), "", staff().other_teacher).status, 404);
  EXPECT_EQ(call("DELETE", room_path(room) + "/invites/" + std::to_string(link.id), "", staff().teacher).status, 204);
  EXPECT_EQ(kid.next("closed")["reason"], "revoked");
  EXPECT_EQ(kid.next("any")["type"], "read_error");
  EXPECT_EQ(kid.close_code(), 1000);
  HttpResult again;
  EXPECT_TRUE(join(link.token, &again).empty());
  EXPECT_EQ(again.status, 404);
  EXPECT_EQ(body_of(again)["error"], "invite_not_found");
  EXPECT_EQ(call("GET", "/api/v1/session", "", cookie).status, 401);
  EXPECT_EQ(call("GET", "/api/v1/speakers", "", cookie).status, 401);
  EXPECT_TRUE(body_of(call("GET", room_path(room), "", staff().teacher))["room"]["invites"].empty());
  teacher.send({{"type", "leave"}});
}

TEST_F(RoomsApiTest, TheTeachersLeaveClosesTheRoomForEveryone) {
  const std::int64_t room = open_room(staff().teacher, new_child(staff().teacher));
  Member teacher(staff().teacher, room);
  const Invite link = invite(staff().teacher, room, "child");
  const std::string cookie = join(link.token);
  Member kid(cookie, room);
  Member admin(staff().admin, room);
  ASSERT_EQ(admin.next("welcome")["you"]["as"], "admin");
  ASSERT_EQ(kid.next("welcome")["type"], "welcome");
  teacher.send({{"type", "leave"}});
  for (Member* m : {&teacher, &kid, &admin}) {
    EXPECT_EQ(m->next("closed")["reason"], "teacher_left");
    EXPECT_EQ(m->next("any")["type"], "read_error");
    EXPECT_EQ(m->close_code(), 1000);
  }
  EXPECT_EQ(call("GET", room_path(room), "", staff().teacher).status, 404);
  EXPECT_EQ(call("GET", "/api/v1/session", "", cookie).status, 401);
  HttpResult again;
  EXPECT_TRUE(join(link.token, &again).empty());
  EXPECT_EQ(again.status, 404);
}

TEST_F(RoomsApiTest, ADroppedTeacherWhoReconnectsWithinTheGraceKeepsTheRoom) {
  const std::int64_t room = open_room(staff().teacher, new_child(staff().teacher));
  const std::string cookie = join(invite(staff().teacher, room, "child").token);
  Member kid(cookie, room);
  ASSERT_EQ(kid.next("welcome")["type"], "welcome");
  {
    Member teacher(staff().teacher, room);
    ASSERT_EQ(teacher.next("welcome")["type"], "welcome");
    boost::beast::error_code ec;
    teacher.viewer().ws().next_layer().close(ec);  // dropped: no close frame
  }
  Member back(staff().teacher, room);
  ASSERT_EQ(back.next("welcome")["type"], "welcome");
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));  // past the 2 s grace
  EXPECT_EQ(call("GET", room_path(room), "", staff().teacher).status, 200);
  kid.send({{"type", "chat"}, {"text", "still here"}});
  EXPECT_EQ(back.next("chat")["text"], "still here");
  // Gone for longer than the grace: the room closes.
  boost::beast::error_code ec;
  back.viewer().ws().next_layer().close(ec);
  EXPECT_EQ(kid.next("closed")["reason"], "teacher_left");
  EXPECT_EQ(call("GET", room_path(room), "", staff().teacher).status, 404);
  EXPECT_EQ(call("GET", "/api/v1/session", "", cookie).status, 401);
}

TEST_F(RoomsApiTest, OpenInviteJoinRevokeAndCloseAreAuditedWithIdsOnly) {
  const std::int64_t room = open_room(staff().teacher, new_child(staff().teacher, "审计童"));
  const Invite link = invite(staff().teacher, room, "parent");
  ASSERT_FALSE(join(link.token).empty());
  ASSERT_EQ(call("DELETE", room_path(room) + "/invites/" + std::to_string(link.id), "", staff().teacher).status, 204);
  ASSERT_EQ(call("DELETE", room_path(room), "", staff().teacher).status, 204);
  const HttpResult log = call("GET", "/api/v1/audit?limit=100", "", staff().admin);
  ASSERT_EQ(log.status, 200);
  EXPECT_EQ(log.body.find("审计童"), std::string::npos);
  EXPECT_EQ(log.body.find(link.token), std::string::npos);
  std::set<std::string> seen;
  const json entries = body_of(log)["entries"];
  for (const json& e : entries)
    if ((e["object_kind"] == "room" && e["object_id"] == room) || (e["object_kind"] == "room_invite" && e["object_id"] == link.id))
      seen.insert(e["action"].get<std::string>() + " " + e["object_kind"].get<std::string>());
  EXPECT_EQ(seen, (std::set<std::string>{"open room", "invite room_invite", "join room", "revoke room_invite", "close room"}));
}

// A server of its own: its rooms go idle after 2 s, its address gets rate limited, and it is stopped.
TEST(RoomsLifetime, IdleRoomsCloseFailedJoinsAreRateLimitedAndShutdownSays1001) {
  ServerProcess s({"--room-idle-seconds", "2"});
  ASSERT_TRUE(s.started()) << s.output();
  const std::string teacher = sign_in_staff(s, "teacher", "idle.teacher");
  const auto post = [&](const std::string& target, const json& body, const std::string& cookie) {
    return http_request(s.port(), "POST", target, body.dump(), "application/json", cookie.empty() ? Headers{} : session_headers(cookie));
  };
  const HttpResult child =
      post("/api/v1/children",
           {{"pseudonym", "x"}, {"birth_year", 2019}, {"hearing", "none"}, {"consent", {{"given_by", "guardian"}, {"date", "2024-02-01"}}}},
           teacher);
  ASSERT_EQ(child.status, 201) << child.body;
  const auto open = [&] {
    const HttpResult r = post("/api/v1/rooms", {{"child", body_of(child)["child"]["id"]}}, teacher);
    EXPECT_EQ(r.status, 201) << r.body;
    return body_of(r)["room"]["id"].get<std::int64_t>();
  };
  {
    const std::int64_t room = open();
    Viewer owner(s.port(), teacher, 0, live_path(room));
    json m;
    do m = owner.read_text();
    while (m["type"] != "closed" && m["type"] != "read_error");
    EXPECT_EQ(m["reason"], "idle") << m.dump();
  }
  // Failed joins count against the address: 20 within the window, then 429 even for a good token.
  const std::int64_t room = open();
  Viewer owner(s.port(), teacher, 0, live_path(room));
  const HttpResult made = post("/api/v1/rooms/" + std::to_string(room) + "/invites", {{"as", "child"}}, teacher);
  int refused = 0;
  for (int i = 0; i < 21; ++i) refused += post("/api/v1/rooms/join", {{"token", "nope" + std::to_string(i)}}, "").status == 404 ? 1 : 0;
  EXPECT_EQ(refused, 20);
  const HttpResult limited = post("/api/v1/rooms/join", {{"token", body_of(made)["token"]}}, "");
  EXPECT_EQ(limited.status, 429) << limited.body;
  EXPECT_FALSE(limited.header("Retry-After").empty());
  // Shutdown: `closed` (shutdown), then close 1001.
  owner.send({{"type", "chat"}, {"text", "keep it open"}});
  std::thread stopper([&s] { EXPECT_EQ(s.stop(), 0); });
  json m;
  do m = owner.read_text();
  while (m["type"] != "closed" && m["type"] != "read_error");
  stopper.join();
  EXPECT_EQ(m["reason"], "shutdown") << m.dump();
  EXPECT_EQ(owner.read_text()["type"], "read_error");
  EXPECT_EQ(owner.ws().reason().code, websocket::close_code::going_away);
}

TEST(RoomsServeOptions, BadRoomTimesExitWithStatus2AndOneLineNamingTheOption) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{{"--room-idle-minutes", "0"},
                                                                                    {"--room-idle-minutes", "1441"},
                                                                                    {"--room-idle-seconds", "-1"},
                                                                                    {"--room-owner-grace-seconds", "0"}})
    expect_serve_refuses(args);
  const CommandOutput help = run_command(::fayin::testing::fayin_binary(), {"serve", "--help"});
  EXPECT_NE(help.out.find("--room-idle-minutes"), std::string::npos);
  EXPECT_EQ(help.out.find("--room-idle-seconds"), std::string::npos);  // a test's option
}

// sessions.id is reused by SQLite (no AUTOINCREMENT): the next session after an invite's signed-out one gets its id.
// Here that is the child's own sign-in with a code, the closest a stranger can come: it is not admitted to the
// room, and the room's close does not sign it out.
TEST_F(RoomsApiTest, ASessionThatReusesARevokedInviteSessionsIdIsNotAdmittedAndOutlivesTheRoom) {
  const std::int64_t child = new_child(staff().teacher, "复用");
  const std::int64_t room = open_room(staff().teacher, child);
  Member teacher(staff().teacher, room);
  ASSERT_EQ(teacher.next("welcome")["type"], "welcome");
  const Invite link = invite(staff().teacher, room, "child");
  const std::string invited = join(link.token);
  ASSERT_FALSE(invited.empty());
  // The invited device signs out: its session is gone, the invite (and its list of sessions) lives on.
  ASSERT_EQ(call("DELETE", "/api/v1/session", "", invited).status, 204);
  ASSERT_EQ(call("GET", "/api/v1/session", "", invited).status, 401);
  const HttpResult code = call("POST", "/api/v1/children/" + std::to_string(child) + "/codes", "", staff().teacher);
  ASSERT_EQ(code.status, 201) << code.body;
  const HttpResult in = call("POST", "/api/v1/session/child", json{{"code", body_of(code)["code"]}}.dump());
  ASSERT_EQ(in.status, 201) << in.body;
  const std::string later = in.header("Set-Cookie").substr(0, in.header("Set-Cookie").find(';'));
  EXPECT_EQ(call("GET", room_path(room), "", later).status, 404);
  EXPECT_EQ(call("GET", "/api/v1/rooms/live", "", later).status, 426);
  Member refused(later, room);
  EXPECT_EQ(refused.next("welcome")["type"], "read_error");
  EXPECT_EQ(refused.close_code(), 4403);
  ASSERT_EQ(call("DELETE", room_path(room), "", staff().teacher).status, 204);
  EXPECT_EQ(call("GET", "/api/v1/session", "", later).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/me/assignments", "", later).status, 200);  // a code's session is a full child session
}

// An invite's session may use only what the room page needs; the rest answers 403 room_session_only.
TEST_F(RoomsApiTest, InviteSessionsAreRoomScoped) {
  const std::int64_t room = open_room(staff().teacher, new_child(staff().teacher, "范围"));
  Member teacher(staff().teacher, room);
  ASSERT_EQ(teacher.next("welcome")["type"], "welcome");
  const std::string cookie = join(invite(staff().teacher, room, "parent").token);
  ASSERT_FALSE(cookie.empty());
  for (const char* allowed : {"/api/v1/session", "/api/v1/heads", "/api/v1/library"})
    EXPECT_EQ(call("GET", allowed, "", cookie).status, 200) << allowed;
  EXPECT_EQ(call("GET", room_path(room), "", cookie).status, 200);
  EXPECT_EQ(handshake_status(server().port(), cookie, "/api/v1/stream"), 101);
  for (const auto& [method, target] : std::vector<std::pair<std::string, std::string>>{{"GET", "/api/v1/me/assignments"},
                                                                                       {"POST", "/api/v1/me/assignments/1/plays"},
                                                                                       {"POST", "/api/v1/me/assignments/1/attempts"},
                                                                                       {"GET", "/api/v1/me/attempts/1/audio"},
                                                                                       {"DELETE", "/api/v1/me/attempts/1"},
                                                                                       {"GET", "/api/v1/speakers"},
                                                                                       {"GET", "/api/v1/phonemes"},
                                                                                       {"POST", "/api/v1/texts"},
                                                                                       {"GET", "/api/v1/children"}}) {
    const HttpResult r = call(method, target, method == "POST" ? R"({"text":"zhi1"})" : "", cookie);
    EXPECT_EQ(r.status, 403) << method << " " << target << ": " << r.body;
    EXPECT_EQ(body_of(r)["error"], "room_session_only") << method << " " << target << ": " << r.body;
  }
  Member parent(cookie, room);
  EXPECT_EQ(parent.next("welcome")["you"]["as"], "parent");
  EXPECT_EQ(call("DELETE", "/api/v1/session", "", cookie).status, 204);
  EXPECT_EQ(call("GET", "/api/v1/session", "", cookie).status, 401);
  teacher.send({{"type", "leave"}});
}

TEST_F(RoomsApiTest, BinaryIsAnsweredWithAnErrorAndAnOversizeMessageCloses1009) {
  const std::int64_t room = open_room(staff().teacher, new_child(staff().teacher));
  Member teacher(staff().teacher, room);
  ASSERT_EQ(teacher.next("welcome")["type"], "welcome");
  teacher.viewer().ws().binary(true);
  teacher.viewer().ws().write(boost::asio::buffer(std::string(R"({"type":"ping","t":1})")));
  const json e = teacher.next("error");
  EXPECT_EQ(e["error"], "bad_message") << e.dump();
  teacher.send({{"type", "chat"}, {"text", std::string(17 * 1024, 'a')}});
  EXPECT_EQ(teacher.next("any")["type"], "read_error");
  EXPECT_EQ(teacher.close_code(), 1009);
  EXPECT_EQ(call("DELETE", room_path(room), "", staff().teacher).status, 204);
}

HttpResult call_on(const ServerProcess& s, const std::string& method, const std::string& target, const json& body,
                   const std::string& cookie) {
  return http_request(s.port(), method, target, body.is_null() ? "" : body.dump(), "application/json",
                      cookie.empty() ? Headers{} : session_headers(cookie));
}

// A server of its own (its joins count against one address): the room, invite and device caps answer 409.
TEST(RoomsLimits, RoomsInvitesAndDevicesBeyondTheirCapsAnswer409) {
  ServerProcess s;
  ASSERT_TRUE(s.started()) << s.output();
  const std::string teacher = sign_in_staff(s, "teacher", "caps.teacher");
  const HttpResult child = call_on(
      s, "POST", "/api/v1/children",
      {{"pseudonym", "c"}, {"birth_year", 2019}, {"hearing", "none"}, {"consent", {{"given_by", "guardian"}, {"date", "2024-02-01"}}}},
      teacher);
  ASSERT_EQ(child.status, 201) << child.body;
  const json open = {{"child", body_of(child)["child"]["id"]}};
  std::int64_t first = 0;
  for (int i = 0; i < 1000; ++i) {
    const HttpResult r = call_on(s, "POST", "/api/v1/rooms", open, teacher);
    ASSERT_EQ(r.status, 201) << i << " " << r.body;
    if (i == 0) first = body_of(r)["room"]["id"].get<std::int64_t>();
  }
  const HttpResult full = call_on(s, "POST", "/api/v1/rooms", open, teacher);
  EXPECT_EQ(full.status, 409) << full.body;
  EXPECT_NE(full.body.find("1000"), std::string::npos) << full.body;
  const std::string invites = "/api/v1/rooms/" + std::to_string(first) + "/invites";
  std::string token;
  for (int i = 0; i < 20; ++i) {
    const HttpResult r = call_on(s, "POST", invites, {{"as", "child"}}, teacher);
    ASSERT_EQ(r.status, 201) << i << " " << r.body;
    if (i == 0) token = body_of(r)["token"];
  }
  const HttpResult no_more = call_on(s, "POST", invites, {{"as", "parent"}}, teacher);
  EXPECT_EQ(no_more.status, 409) << no_more.body;
  EXPECT_NE(no_more.body.find("20"), std::string::npos) << no_more.body;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(call_on(s, "POST", "/api/v1/rooms/join", {{"token", token}}, "").status, 200) << i;
  const HttpResult ninth = call_on(s, "POST", "/api/v1/rooms/join", {{"token", token}}, "");
  EXPECT_EQ(ninth.status, 409) << ninth.body;
  EXPECT_NE(ninth.body.find("8 devices"), std::string::npos) << ninth.body;
  EXPECT_TRUE(ninth.header("Set-Cookie").empty());
}

// The live channel re-checks its session (here every second): the teacher's sign-out in another request closes
// their channel with 4403; the child's channel stays until the owner's grace closes the room.
TEST(RoomsSessions, ASignOutElsewhereClosesTheLiveChannelWith4403) {
  ServerProcess s({"--room-session-check-seconds", "1"});
  ASSERT_TRUE(s.started()) << s.output();
  const std::string teacher = sign_in_staff(s, "teacher", "check.teacher");
  const HttpResult child = call_on(
      s, "POST", "/api/v1/children",
      {{"pseudonym", "c"}, {"birth_year", 2019}, {"hearing", "none"}, {"consent", {{"given_by", "guardian"}, {"date", "2024-02-01"}}}},
      teacher);
  ASSERT_EQ(child.status, 201) << child.body;
  const HttpResult opened = call_on(s, "POST", "/api/v1/rooms", {{"child", body_of(child)["child"]["id"]}}, teacher);
  ASSERT_EQ(opened.status, 201) << opened.body;
  const std::int64_t room = body_of(opened)["room"]["id"].get<std::int64_t>();
  Viewer owner(s.port(), teacher, 0, live_path(room));
  ASSERT_EQ(owner.read_text()["type"], "welcome");
  owner.send({{"type", "chat"}, {"text", "active"}});
  ASSERT_EQ(call_on(s, "DELETE", "/api/v1/session", nullptr, teacher).status, 204);
  json m;
  do m = owner.read_text();
  while (m["type"] != "read_error");
  EXPECT_EQ(owner.ws().reason().code, 4403) << m.dump();
  EXPECT_FALSE(owner.ws().reason().reason.empty());
}

}  // namespace
}  // namespace fayin::testing
