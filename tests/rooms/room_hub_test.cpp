// The room hub (rooms/room_hub.hpp) with a fake clock and fake connections: who is admitted, the teacher's
// control reaching every member with the same seq and anchor, late joiners, chat, presence at most 4 per second,
// revocation, the owner leaving or dropping, the idle close and shutdown.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <vector>

#include "auth/token.hpp"
#include "rooms/room_hub.hpp"

namespace fayin::rooms {
namespace {

using nlohmann::json;

class FakeConnection : public Connection {
 public:
  void send(std::shared_ptr<const std::string> text) override { got.push_back(json::parse(*text)); }
  void close(std::uint16_t code, std::string_view reason) override {
    closed_code = code;
    closed_reason = reason;
  }
  // The messages of a type, in order.
  std::vector<json> of(const std::string& type) const {
    std::vector<json> out;
    for (const json& j : got)
      if (j["type"] == type) out.push_back(j);
    return out;
  }
  std::vector<json> got;
  std::optional<std::uint16_t> closed_code;
  std::string closed_reason;
};

const Identity kTeacher{10, "ms.li", auth::Role::teacher, 100, "hash-100"};
const Identity kOtherTeacher{11, "mr.wu", auth::Role::teacher, 101, "hash-101"};
const Identity kAdmin{1, "admin", auth::Role::admin, 102, "hash-102"};
constexpr std::int64_t kChild = 50;

// A stand-in for a session token's hash: what matters is that two sessions' differ.
std::string hash_of(std::int64_t session_id) { return "hash-" + std::to_string(session_id); }
Identity child_session(std::int64_t session_id, std::string hash) {
  return Identity{kChild, "child-50", auth::Role::child, session_id, std::move(hash)};
}

class RoomHubTest : public ::testing::Test {
 protected:
  RoomHubTest() {
    hub.on_ended([this](const Ended& e) { ended.push_back(e); });
    room = hub.open(kTeacher, kChild, "小明")->id;
  }

  // A child's session opened with a fresh invite (as the join route does).
  Identity invited(const std::string& as, std::int64_t session_id) {
    auto made = hub.invite(room, kTeacher, as);
    EXPECT_TRUE(made);
    auto target = hub.find_invite(made->token);
    EXPECT_TRUE(target);
    EXPECT_TRUE(hub.attach_session(target->invite_id, {session_id, hash_of(session_id)}));
    last_token = made->token;
    last_invite = made->invite.id;
    return child_session(session_id, hash_of(session_id));
  }

  std::shared_ptr<FakeConnection> join(const Identity& who, ConnectionId* id = nullptr) {
    auto c = std::make_shared<FakeConnection>();
    auto joined = hub.connect(room, who, c);
    EXPECT_TRUE(joined) << (joined ? 0 : joined.error());
    if (id && joined) *id = *joined;
    return c;
  }

  void say(ConnectionId id, const json& m) { hub.receive(id, m.dump()); }

  std::int64_t now = 1'700'000'000'000;
  RoomHub hub{HubOptions{.idle_ms = 60'000, .owner_grace_ms = 20'000, .session_check_ms = 30'000}, [this] { return now; }};
  std::vector<Ended> ended;
  std::int64_t room = 0;
  std::string last_token;
  std::int64_t last_invite = 0;
};

const json kLoad = {{"type", "control"}, {"action", "load"}, {"clips", {{{"id", "c1"}, {"text", "zhi1"}, {"frames", 60}, {"fps", 60}}}}};

TEST_F(RoomHubTest, OwnerAdminAndInvitedSessionsAreAdmittedOthersRefused) {
  const Identity child = invited("child", 500);
  EXPECT_TRUE(hub.find(room, kTeacher));
  EXPECT_TRUE(hub.find(room, kAdmin));
  EXPECT_TRUE(hub.find(room, child));
  EXPECT_FALSE(hub.find(room, kOtherTeacher));
  EXPECT_FALSE(hub.find(room, child_session(999, hash_of(999))));  // the child, not by invite
  EXPECT_TRUE(hub.find(room, kTeacher)->invites.size() == 1);
  EXPECT_EQ(hub.list(kTeacher).size(), 1u);
  EXPECT_EQ(hub.list(kOtherTeacher).size(), 0u);
  EXPECT_EQ(hub.list(kAdmin).size(), 1u);

  auto c = std::make_shared<FakeConnection>();
  EXPECT_EQ(hub.connect(room, kOtherTeacher, c).error(), kCloseForbidden);
  EXPECT_EQ(hub.connect(room + 12345, kTeacher, c).error(), kCloseNotFound);
  EXPECT_FALSE(hub.invite(room, kOtherTeacher, "child"));
  EXPECT_FALSE(hub.invite(room, kAdmin, "child"));  // invites are the owner's
  EXPECT_EQ(hub.invite(room, kTeacher, "uncle").error().kind, RoomError::Kind::bad_input);
  EXPECT_FALSE(hub.close(room, kOtherTeacher));
  EXPECT_FALSE(hub.revoke(room, last_invite, kOtherTeacher));
  EXPECT_TRUE(c->got.empty());
}

TEST_F(RoomHubTest, OwnersControlReachesEveryoneWithTheSameSeqAndAnchor) {
  ConnectionId teacher_id = 0, child_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  auto child = join(invited("child", 500), &child_id);
  auto parent = join(invited("parent", 501));
  say(teacher_id, kLoad);
  now += 40;
  say(teacher_id, {{"type", "control"}, {"action", "play"}, {"speed", 0.25}});
  for (const auto& c : {teacher, child, parent}) {
    const auto states = c->of("state");
    ASSERT_EQ(states.size(), 2u);
    EXPECT_EQ(states[1]["state"]["seq"], 2);
    EXPECT_EQ(states[1]["state"]["anchor_ms"], now);
    EXPECT_EQ(states[1]["state"]["playing"], true);
    EXPECT_EQ(states[1]["server_ms"], now);
  }
  // The followers got the very message the teacher got (every field of the state, and server_ms).
  EXPECT_EQ(child->of("state")[1], teacher->of("state")[1]);
  EXPECT_EQ(parent->of("state")[1], teacher->of("state")[1]);
  // A follower's control changes nothing, for anyone.
  say(child_id, {{"type", "control"}, {"action", "pause"}});
  ASSERT_EQ(child->of("error").size(), 1u);
  EXPECT_EQ(child->of("error")[0]["error"], "not_owner");
  EXPECT_EQ(teacher->of("state").size(), 2u);
  EXPECT_EQ(child->of("state").size(), 2u);
  EXPECT_FALSE(child->closed_code);  // the connection stays open

  // A late joiner starts from the current state.
  now += 1000;
  auto late = join(kAdmin);
  ASSERT_EQ(late->of("welcome").size(), 1u);
  const json w = late->of("welcome")[0];
  EXPECT_EQ(w["state"], teacher->of("state")[1]["state"]);
  EXPECT_EQ(w["server_ms"], now);
  EXPECT_EQ(w["you"]["as"], "admin");
  EXPECT_TRUE(w["room"].contains("invites"));
  EXPECT_FALSE(child->of("welcome")[0]["room"].contains("invites"));  // a follower does not see the links
  EXPECT_EQ(child->of("welcome")[0]["you"]["name"], "小明");
  EXPECT_EQ(w["members"].size(), 4u);
}

TEST_F(RoomHubTest, PingIsAnsweredAtOnceWithTheServerClock) {
  ConnectionId id = 0;
  auto c = join(kTeacher, &id);
  say(id, {{"type", "ping"}, {"t", 12.5}});
  ASSERT_EQ(c->of("pong").size(), 1u);
  EXPECT_EQ(c->of("pong")[0]["t"], 12.5);
  EXPECT_EQ(c->of("pong")[0]["server_ms"], now);
}

TEST_F(RoomHubTest, ChatReachesAllAndTheLast50ComeWithWelcome) {
  ConnectionId teacher_id = 0, child_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  auto child = join(invited("child", 500), &child_id);
  say(child_id, {{"type", "chat"}, {"text", "你好"}});
  now += 1000;
  ASSERT_EQ(teacher->of("chat").size(), 1u);
  EXPECT_EQ(teacher->of("chat")[0]["text"], "你好");
  EXPECT_EQ(teacher->of("chat")[0]["from"]["as"], "child");
  EXPECT_EQ(child->of("chat").size(), 1u);
  for (int i = 0; i < 60; ++i) {
    say(teacher_id, {{"type", "chat"}, {"text", "m" + std::to_string(i)}});
    now += 250;  // 4 a second: under the limit
  }
  say(teacher_id, {{"type", "chat"}, {"text", ""}});
  say(teacher_id, {{"type", "chat"}, {"text", std::string(501, 'a')}});
  std::string long_chinese;
  for (int i = 0; i < 500; ++i) long_chinese += "好";
  say(teacher_id, {{"type", "chat"}, {"text", long_chinese}});
  EXPECT_EQ(teacher->of("error").size(), 2u);  // empty and 501; 500 Chinese characters (1500 bytes) pass
  auto late = join(kAdmin);
  const json chat = late->of("welcome")[0]["chat"];
  ASSERT_EQ(chat.size(), kChatHistory);
  EXPECT_EQ(chat[0]["text"], "m11");
}

TEST_F(RoomHubTest, PresenceIsSentAtMostFourTimesASecond) {
  ConnectionId teacher_id = 0, child_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  auto child = join(invited("child", 500), &child_id);
  const std::size_t before = teacher->of("presence").size();
  for (int i = 0; i < 100; ++i) {
    say(child_id, {{"type", "report"}, {"frame", i}});
    now += 10;  // 100 reports in one second
    hub.tick();
  }
  const auto presence = teacher->of("presence");
  EXPECT_LE(presence.size() - before, 5u);
  EXPECT_GE(presence.size() - before, 3u);
  now += 300;
  hub.tick();
  const json last = teacher->of("presence").back()["members"];
  ASSERT_EQ(last.size(), 2u);
  EXPECT_EQ(last[1]["frame"], 99);  // the held-back one carries the latest report
  EXPECT_EQ(last[1]["connected"], true);
  hub.disconnect(child_id);
  now += 300;
  hub.tick();
  EXPECT_EQ(teacher->of("presence").back()["members"][1]["connected"], false);
}

TEST_F(RoomHubTest, RevokingAnInviteClosesItsMembersAndEndsItsSessions) {
  ConnectionId teacher_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  auto child = join(invited("child", 500));
  const std::string token = last_token;
  ASSERT_TRUE(hub.attach_session(last_invite, {501, hash_of(501)}));  // a second device of the same invite
  auto second = join(child_session(501, hash_of(501)));
  ASSERT_TRUE(hub.revoke(room, last_invite, kTeacher));
  for (const auto& c : {child, second}) {
    ASSERT_FALSE(c->of("closed").empty());
    EXPECT_EQ(c->of("closed")[0]["reason"], "revoked");
    EXPECT_EQ(c->closed_code, kCloseNormal);
  }
  EXPECT_FALSE(teacher->closed_code);
  EXPECT_FALSE(hub.find_invite(token));
  EXPECT_EQ(hub.attach_session(last_invite, {502, hash_of(502)}).error().kind, RoomError::Kind::not_found);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].invite_id, last_invite);
  EXPECT_EQ(ended[0].sessions, (std::vector<InviteSession>{{500, hash_of(500)}, {501, hash_of(501)}}));
  EXPECT_EQ(ended[0].child_user_id, kChild);
  EXPECT_EQ(hub.connect(room, child_session(500, hash_of(500)), std::make_shared<FakeConnection>()).error(), kCloseForbidden);
  EXPECT_TRUE(hub.find(room, kTeacher)->invites.empty());
}

TEST_F(RoomHubTest, OwnersLeaveClosesTheRoomForEveryone) {
  ConnectionId teacher_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  auto child = join(invited("child", 500));
  const std::string token = last_token;
  say(teacher_id, {{"type", "leave"}});
  for (const auto& c : {teacher, child}) {
    ASSERT_EQ(c->of("closed").size(), 1u);
    EXPECT_EQ(c->of("closed")[0]["reason"], "teacher_left");
    EXPECT_EQ(c->closed_code, kCloseNormal);
  }
  EXPECT_EQ(hub.room_count(), 0u);
  EXPECT_FALSE(hub.find_invite(token));
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].reason, CloseReason::teacher_left);
  EXPECT_EQ(ended[0].actor_user_id, kTeacher.user_id);
  EXPECT_EQ(ended[0].sessions, (std::vector<InviteSession>{{500, hash_of(500)}}));
}

TEST_F(RoomHubTest, AFollowersLeaveClosesOnlyItsConnection) {
  join(kTeacher);
  ConnectionId child_id = 0;
  auto child = join(invited("child", 500), &child_id);
  say(child_id, {{"type", "leave"}});
  EXPECT_EQ(child->closed_code, kCloseNormal);
  EXPECT_TRUE(child->of("closed").empty());
  EXPECT_EQ(hub.room_count(), 1u);
}

TEST_F(RoomHubTest, ADroppedOwnerWhoReturnsWithinTheGraceKeepsTheRoom) {
  ConnectionId teacher_id = 0;
  join(kTeacher, &teacher_id);
  auto child = join(invited("child", 500));
  hub.disconnect(teacher_id);
  now += 19'000;
  hub.tick();
  EXPECT_EQ(hub.room_count(), 1u);
  ConnectionId again = 0;
  join(kTeacher, &again);
  now += 30'000;
  hub.tick();
  EXPECT_EQ(hub.room_count(), 1u);
  hub.disconnect(again);
  now += 20'000;
  hub.tick();
  EXPECT_EQ(hub.room_count(), 0u);
  ASSERT_FALSE(child->of("closed").empty());
  EXPECT_EQ(child->of("closed")[0]["reason"], "teacher_left");
}

TEST_F(RoomHubTest, ARoomWithoutControlOrChatClosesAfterTheIdleTime) {
  ConnectionId teacher_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  now += 50'000;
  say(teacher_id, {{"type", "chat"}, {"text", "still here"}});
  now += 50'000;
  say(teacher_id, {{"type", "report"}, {"frame", 1}});  // reports and pings are not activity
  hub.tick();
  EXPECT_EQ(hub.room_count(), 1u);
  now += 10'000;
  hub.tick();
  EXPECT_EQ(hub.room_count(), 0u);
  EXPECT_EQ(teacher->of("closed").at(0)["reason"], "idle");
  EXPECT_EQ(ended.at(0).reason, CloseReason::idle);
  EXPECT_EQ(ended.at(0).actor_user_id, 0);
}

TEST_F(RoomHubTest, DeleteByTheOwnerOrAnAdminCloses) {
  auto teacher = join(kTeacher);
  ASSERT_TRUE(hub.close(room, kAdmin));
  EXPECT_EQ(teacher->of("closed").at(0)["reason"], "closed");
  EXPECT_FALSE(hub.close(room, kTeacher));  // gone
}

TEST_F(RoomHubTest, ShutdownClosesEveryRoomWith1001AndRefusesNewOnes) {
  auto teacher = join(kTeacher);
  hub.close_all();
  EXPECT_EQ(teacher->of("closed").at(0)["reason"], "shutdown");
  EXPECT_EQ(teacher->closed_code, kCloseGoingAway);
  EXPECT_EQ(hub.open(kTeacher, kChild, "x").error().kind, RoomError::Kind::closing);
}

TEST_F(RoomHubTest, BadMessagesAreAnsweredAndTheConnectionStays) {
  ConnectionId id = 0;
  auto c = join(kTeacher, &id);
  for (const std::string text :
       {"not json", "[1]", R"({"type":3})", R"({"type":"dance"})", R"({"type":"report","frame":-2})", R"({"type":"ping"})",
        R"({"type":"control","action":"play"})", R"({"a":[[[[[[1]]]]]],"type":"ping","t":1})"})
    hub.receive(id, text);
  const auto errors = c->of("error");
  ASSERT_EQ(errors.size(), 8u);
  for (const json& e : errors) EXPECT_EQ(e["error"], "bad_message") << e.dump();
  EXPECT_FALSE(c->closed_code);
}

TEST_F(RoomHubTest, IdsAreDistinctAndInviteTokensAreLongRandomStrings) {
  auto a = hub.invite(room, kTeacher, "child");
  auto b = hub.invite(room, kTeacher, "child");
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->token, b->token);
  EXPECT_EQ(a->token.size(), auth::kTokenLength);  // auth's session tokens: 256 bits of base64url
  EXPECT_NE(a->invite.id, b->invite.id);
  EXPECT_NE(a->invite.id, room);
  for (std::size_t i = 2; i < kMaxInvitesPerRoom; ++i) ASSERT_TRUE(hub.invite(room, kTeacher, "parent"));
  EXPECT_EQ(hub.invite(room, kTeacher, "parent").error().kind, RoomError::Kind::full);
}

// sessions.id is reused by SQLite once a session is gone: a later session with the id of an invite's revoked one
// (another user's, or even the child's own from a code) is not admitted, and the room's close does not end it.
TEST_F(RoomHubTest, AReusedSessionIdIsNeitherAdmittedNorEndedWithTheRoom) {
  join(kTeacher);
  const Identity child = invited("child", 500);
  const std::int64_t first = last_invite;
  ASSERT_TRUE(hub.revoke(room, first, kTeacher));
  const Identity same_id_other_user{kOtherTeacher.user_id, kOtherTeacher.name, auth::Role::teacher, 500, "hash-later"};
  const Identity same_id_same_child = child_session(500, "hash-later");
  for (const Identity& later : {same_id_other_user, same_id_same_child}) {
    EXPECT_FALSE(hub.find(room, later));
    EXPECT_EQ(hub.connect(room, later, std::make_shared<FakeConnection>()).error(), kCloseForbidden);
  }
  // An invite session of another user (were one ever attached) is refused too: invites admit the room's child.
  const Identity second = invited("child", 600);
  EXPECT_TRUE(hub.find(room, second));
  EXPECT_FALSE(hub.find(room, Identity{kChild + 1, "x", auth::Role::child, 600, hash_of(600)}));
  EXPECT_FALSE(hub.find(room, Identity{kChild, "x", auth::Role::rater, 600, hash_of(600)}));
  ended.clear();
  ASSERT_TRUE(hub.close(room, kTeacher));
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].sessions, (std::vector<InviteSession>{{600, hash_of(600)}}));  // not the later session 500
  (void)child;
}

TEST_F(RoomHubTest, AnInviteAdmitsAtMostEightDevices) {
  invited("child", 500);
  for (std::int64_t s = 501; s < 500 + static_cast<std::int64_t>(kMaxSessionsPerInvite); ++s)
    ASSERT_TRUE(hub.attach_session(last_invite, {s, hash_of(s)}));
  const auto over = hub.attach_session(last_invite, {900, hash_of(900)});
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().kind, RoomError::Kind::full);
  EXPECT_NE(over.error().message.find("8"), std::string::npos) << over.error().message;
}

TEST_F(RoomHubTest, AMembersConnectionsAreCappedButTheOwnerIsAlwaysAdmitted) {
  const Identity child = invited("child", 500);
  std::vector<std::shared_ptr<FakeConnection>> held;
  for (std::size_t i = 0; i < kMaxConnectionsPerMember; ++i) held.push_back(join(child));
  EXPECT_EQ(hub.connect(room, child, std::make_shared<FakeConnection>()).error(), kCloseForbidden);
  // Fill the room with other invites' devices; the owner still gets in, a follower does not.
  while (true) {
    const Identity more = invited("parent", 1000 + static_cast<std::int64_t>(held.size()));
    bool full = false;
    for (std::size_t i = 0; i < kMaxConnectionsPerMember && !full; ++i) {
      auto c = std::make_shared<FakeConnection>();
      auto joined = hub.connect(room, more, c);
      if (!joined) {
        EXPECT_EQ(joined.error(), kCloseForbidden);
        full = true;
      } else {
        held.push_back(c);
      }
    }
    if (full) break;
  }
  EXPECT_EQ(held.size(), kMaxConnectionsPerRoom);
  auto teacher = join(kTeacher);
  EXPECT_EQ(teacher->of("welcome").size(), 1u);
  auto teacher_again = join(kTeacher);
  EXPECT_EQ(teacher_again->of("welcome").size(), 1u);
}

TEST_F(RoomHubTest, ChatIsLimitedToFiveASecondPerMemberAndAFloodIsNotActivity) {
  ConnectionId teacher_id = 0, child_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  auto child = join(invited("child", 500), &child_id);
  for (int i = 0; i < 8; ++i) say(child_id, {{"type", "chat"}, {"text", "hi " + std::to_string(i)}});
  EXPECT_EQ(teacher->of("chat").size(), kChatPerSecond);
  ASSERT_EQ(child->of("error").size(), 3u);
  EXPECT_EQ(child->of("error")[0]["error"], "rate_limited");
  say(teacher_id, {{"type", "chat"}, {"text", "the teacher has a limit of their own"}});
  EXPECT_EQ(child->of("chat").size(), kChatPerSecond + 1);
  now += 1000;
  say(child_id, {{"type", "chat"}, {"text", "again"}});
  EXPECT_EQ(teacher->of("chat").size(), kChatPerSecond + 2);
  // Refused chat keeps nobody from the idle close: only the accepted ones moved it.
  const std::int64_t last_accepted = now;
  for (int i = 0; i < 100; ++i) {
    now = last_accepted + 1 + i * 10;  // 100 a second, all refused after the first 4
    say(child_id, {{"type", "chat"}, {"text", "flood"}});
  }
  now = last_accepted + 60'000 - 1;
  hub.tick();
  EXPECT_EQ(hub.room_count(), 1u);
  now = (last_accepted + 1 + 30) + 60'000;  // 60 s after the last accepted one (the 4th of the flood)
  hub.tick();
  EXPECT_EQ(hub.room_count(), 0u);
}

TEST_F(RoomHubTest, ChannelsWhoseSessionEndedAreClosedAtTheNextCheck) {
  std::vector<LiveSession> asked;
  bool teacher_alive = true;
  hub.on_session_check([&](const LiveSession& s) {
    asked.push_back(s);
    return s.session_hash != kTeacher.session_hash || teacher_alive;
  });
  ConnectionId teacher_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  auto teacher_tab = join(kTeacher);
  auto child = join(invited("child", 500));
  hub.tick();              // starts the interval
  say(teacher_id, kLoad);  // activity: the teacher's session is touched at the check
  now += 30'000;
  hub.tick();
  ASSERT_EQ(asked.size(), 2u);  // one question per session, not per tab
  for (const LiveSession& s : asked) EXPECT_EQ(s.active, s.session_hash == kTeacher.session_hash) << s.session_hash;
  EXPECT_FALSE(teacher->closed_code);
  teacher_alive = false;  // signed out elsewhere
  now += 10'000;
  say(teacher_id, {{"type", "chat"}, {"text", "keeps the room from its idle close"}});
  hub.tick();
  EXPECT_FALSE(teacher->closed_code);  // not yet: the next check is 30 s after the last
  now += 20'000;
  hub.tick();
  EXPECT_EQ(teacher->closed_code, kCloseForbidden);
  EXPECT_EQ(teacher_tab->closed_code, kCloseForbidden);
  EXPECT_FALSE(child->closed_code);
  EXPECT_EQ(hub.room_count(), 1u);  // the owner's grace starts now
}

TEST_F(RoomHubTest, ARoomThatMayNotContinueClosesAtTheNextCheck) {
  std::vector<std::int64_t> asked;
  bool child_erased = false;
  hub.on_room_check([&](const RoomInfo& info) {
    asked.push_back(info.child_id);
    return !child_erased;
  });
  ConnectionId teacher_id = 0;
  auto teacher = join(kTeacher, &teacher_id);
  hub.tick();  // starts the interval
  now += 30'000;
  hub.tick();
  EXPECT_EQ(asked, std::vector<std::int64_t>{kChild});
  EXPECT_EQ(hub.room_count(), 1u);
  say(teacher_id, {{"type", "chat"}, {"text", "keeps the room from its idle close"}});
  child_erased = true;
  now += 29'999;
  hub.tick();
  EXPECT_EQ(hub.room_count(), 1u) << "not before the next check";
  now += 1;
  hub.tick();
  EXPECT_EQ(hub.room_count(), 0u);
  EXPECT_EQ(teacher->closed_code, kCloseNormal);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].reason, CloseReason::closed);
}

TEST_F(RoomHubTest, AListenerThatThrowsDoesNotLoseTheOtherRoomsSessions) {
  std::vector<std::int64_t> seen;
  hub.on_ended([&](const Ended& e) {
    seen.push_back(e.room_id);
    if (seen.size() == 1) throw std::runtime_error("the store is gone");
  });
  const std::int64_t second = hub.open(kTeacher, kChild, "小明")->id;
  hub.close_all();
  EXPECT_EQ(seen, (std::vector<std::int64_t>{room, second}));
}

}  // namespace
}  // namespace fayin::rooms
