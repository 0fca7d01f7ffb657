#include "rooms/room_hub.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <deque>
#include <iterator>
#include <utility>

#include <spdlog/spdlog.h>

#include "auth/token.hpp"
#include "http/json_body.hpp"
#include "http/metrics.hpp"
#include "text/utf8.hpp"
#include "ws/messages.hpp"

namespace fayin::rooms {
namespace {

using nlohmann::json;
using Text = std::shared_ptr<const std::string>;
using ws::error_message;
using ws::text_of;

}  // namespace

std::string_view to_string(CloseReason reason) {
  switch (reason) {
    case CloseReason::teacher_left: return "teacher_left";
    case CloseReason::closed: return "closed";
    case CloseReason::idle: return "idle";
    case CloseReason::revoked: return "revoked";
    case CloseReason::shutdown: return "shutdown";
  }
  return "closed";
}

json room_json(const RoomInfo& room, bool with_invites) {
  json out = {{"id", room.id},
              {"owner", {{"id", room.owner_id}, {"name", room.owner_name}}},
              {"child", {{"id", room.child_id}, {"pseudonym", room.child_pseudonym}}},
              {"opened_s", room.opened_s}};
  if (!with_invites) return out;
  json invites = json::array();
  for (const InviteInfo& i : room.invites)
    invites.push_back({{"id", i.id}, {"as", i.as}, {"created_s", i.created_s}, {"joined", i.joined}});
  out["invites"] = std::move(invites);
  return out;
}

struct RoomHub::Room {
  struct Invite {
    InviteInfo info;
    std::string hash;                     // of its token
    std::vector<InviteSession> sessions;  // opened by joins with it
  };
  struct Member {
    int id = 0;
    std::string name;
    std::string as;  // teacher (the owner), admin, child, parent
    std::int64_t user_id = 0;
    std::int64_t invite_id = 0;  // 0: the owner or an admin
    std::map<ConnectionId, std::weak_ptr<Connection>> connections;
    std::optional<std::int64_t> frame;  // the last reported
    std::deque<std::int64_t> chat_ms;   // when its last kChatPerSecond chat messages came
  };

  RoomInfo info;  // invites left empty: made from `invites` when asked
  std::map<std::int64_t, Invite> invites;
  std::map<int, Member> members;
  int last_member = 0;
  RoomState state;
  std::deque<json> chat;
  std::int64_t last_activity_ms = 0;
  std::int64_t owner_away_since_ms = 0;  // -1 while the owner has a connection
  std::int64_t last_presence_ms = -kPresenceInterval_ms;
  bool presence_pending = false;

  RoomInfo described() const {
    RoomInfo r = info;
    for (const auto& [id, invite] : invites) r.invites.push_back(invite.info);
    return r;
  }
  bool owns(const Identity& who) const { return who.user_id == info.owner_id; }
  bool is_owner(const Member& m) const { return m.user_id == info.owner_id && m.invite_id == 0; }
  bool manages(const Identity& who) const { return owns(who) || who.role == auth::Role::admin; }
  // The invite that opened who's session: the room's child, by session id and token hash (an id alone may
  // name a later, unrelated session once SQLite reuses it).
  const Invite* invite_of_session(const Identity& who) const {
    if (who.role != auth::Role::child || who.user_id != info.child_id || who.session_hash.empty()) return nullptr;
    const InviteSession key{who.session_id, who.session_hash};
    for (const auto& [id, invite] : invites)
      if (std::find(invite.sessions.begin(), invite.sessions.end(), key) != invite.sessions.end()) return &invite;
    return nullptr;
  }
  bool admits(const Identity& who) const { return manages(who) || invite_of_session(who) != nullptr; }
  std::size_t connection_count() const {
    std::size_t n = 0;
    for (const auto& [id, m] : members) n += m.connections.size();
    return n;
  }
  json members_json() const {
    json out = json::array();
    for (const auto& [id, m] : members)
      out.push_back({{"member", m.id},
                     {"name", m.name},
                     {"as", m.as},
                     {"connected", !m.connections.empty()},
                     {"frame", m.frame ? json(*m.frame) : json(nullptr)}});
    return out;
  }
};

// What a call found to say. Sends and closes are posted, in the order they were made, before the lock is
// released (post_locked); the Ended entries go to the listener after it (finish), and when there are any, the
// sends and closes wait for the listener (finish) so that no member hears "closed" while its session lives.
struct RoomHub::Outbox {
  struct Item {
    std::weak_ptr<Connection> to;
    Text text;               // a send, or
    std::uint16_t code = 0;  // a close (code != 0) with reason
    std::string reason;
  };
  std::vector<Item> items;
  std::vector<Ended> ended;
  std::function<void(const Ended&)> listener;
  std::vector<std::shared_ptr<Connection>> keep;  // released after the lock: a last reference never dies under it

  void send(std::weak_ptr<Connection> to, Text text) { items.push_back({std::move(to), std::move(text), 0, {}}); }
  void close(std::weak_ptr<Connection> to, std::uint16_t code, std::string reason) {
    items.push_back({std::move(to), nullptr, code, std::move(reason)});
  }
  void to_room(const Room& room, const Text& text) {
    for (const auto& [id, m] : room.members)
      for (const auto& [cid, c] : m.connections) send(c, text);
  }
};

RoomHub::RoomHub(HubOptions options, std::function<std::int64_t()> now_ms, http::Metrics* metrics)
    : options_(options), now_ms_(std::move(now_ms)), metrics_(metrics) {}

RoomHub::~RoomHub() = default;

void RoomHub::on_ended(std::function<void(const Ended&)> listener) {
  std::lock_guard lock(mutex_);
  listener_ = std::move(listener);
}

void RoomHub::on_session_check(std::function<bool(const LiveSession&)> alive) {
  std::lock_guard lock(mutex_);
  session_alive_ = std::move(alive);
}

void RoomHub::on_room_check(std::function<bool(const RoomInfo&)> may_continue) {
  std::lock_guard lock(mutex_);
  room_may_continue_ = std::move(may_continue);
}

void RoomHub::post_locked(Outbox& out) {
  // A call that ended rooms or invites ends their sessions first (finish, outside the lock) and only then tells
  // the members, so that a member told "closed" already finds its session gone.
  if (!out.ended.empty()) {
    out.listener = listener_;
    return;
  }
  send_items(out);
}

void RoomHub::send_items(Outbox& out) {
  for (Outbox::Item& item : out.items) {
    auto c = item.to.lock();
    if (!c) continue;
    if (item.code)
      c->close(item.code, item.reason);
    else
      c->send(std::move(item.text));
    out.keep.push_back(std::move(c));
  }
  out.items.clear();
}

// Every Ended entry reaches the listener, even when one of them throws (its sessions would otherwise outlive
// the room); then the sends and closes post_locked held back for it.
void RoomHub::finish(Outbox& out) {
  if (out.listener) {
    for (const Ended& e : out.ended) {
      try {
        out.listener(e);
      } catch (const std::exception& ex) {
        spdlog::error("event=room_ended_failed room={} invite={} error=\"{}\"", e.room_id, e.invite_id, ex.what());
      }
    }
  }
  send_items(out);
  out.keep.clear();
}

// Ids count up from the clock's Unix ms at the first one, so that the audit log's ids of rooms and invites do
// not repeat across restarts.
std::int64_t RoomHub::next_id_locked() {
  last_id_ = std::max(last_id_ + 1, now_ms_());
  return last_id_;
}

std::expected<RoomInfo, RoomError> RoomHub::open(const Identity& owner, std::int64_t child_id, std::string child_pseudonym) {
  std::lock_guard lock(mutex_);
  if (closing_) return std::unexpected(RoomError{RoomError::Kind::closing, "rooms: the server is shutting down"});
  if (rooms_.size() >= kMaxRooms)
    return std::unexpected(
        RoomError{RoomError::Kind::full, fmt::format("rooms: {} rooms are open, the most this server holds", kMaxRooms)});
  const std::int64_t now = now_ms_();
  auto room = std::make_unique<Room>();
  room->info = RoomInfo{next_id_locked(), owner.user_id, owner.name, child_id, std::move(child_pseudonym), now / 1000, {}};
  room->state.anchor_ms = now;
  room->last_activity_ms = now;
  room->owner_away_since_ms = now;  // the grace runs from the open until the owner's page connects
  Room::Member& m = room->members[++room->last_member];
  m.id = room->last_member;
  m.name = owner.name;
  m.as = "teacher";
  m.user_id = owner.user_id;
  RoomInfo described = room->described();
  rooms_.emplace(described.id, std::move(room));
  update_gauges_locked();
  return described;
}

std::vector<RoomInfo> RoomHub::list(const Identity& who) const {
  std::lock_guard lock(mutex_);
  std::vector<RoomInfo> out;
  for (const auto& [id, room] : rooms_)
    if (room->owns(who) || who.role == auth::Role::admin) out.push_back(room->described());
  return out;
}

std::optional<RoomInfo> RoomHub::find(std::int64_t room_id, const Identity& who) const {
  std::lock_guard lock(mutex_);
  const auto it = rooms_.find(room_id);
  if (it == rooms_.end() || !it->second->admits(who)) return std::nullopt;
  return it->second->described();
}

bool RoomHub::may_manage(std::int64_t room_id, const Identity& who) const {
  std::lock_guard lock(mutex_);
  const auto it = rooms_.find(room_id);
  return it != rooms_.end() && it->second->manages(who);
}

bool RoomHub::close(std::int64_t room_id, const Identity& who, CloseReason reason) {
  Outbox out;
  {
    std::lock_guard lock(mutex_);
    const auto it = rooms_.find(room_id);
    if (it == rooms_.end() || !it->second->manages(who)) return false;
    close_locked(it, reason, who.user_id, out);
    post_locked(out);
  }
  finish(out);
  return true;
}

void RoomHub::close_locked(std::map<std::int64_t, std::unique_ptr<Room>>::iterator it, CloseReason reason, std::int64_t actor,
                           Outbox& out) {
  Room& room = *it->second;
  out.to_room(room, text_of({{"type", "closed"}, {"reason", to_string(reason)}}));
  const std::uint16_t code = reason == CloseReason::shutdown ? kCloseGoingAway : kCloseNormal;
  Ended ended{room.info.id, 0, reason, actor, room.info.child_id, {}};
  for (auto& [id, m] : room.members)
    for (auto& [cid, c] : m.connections) {
      out.close(c, code, std::string(to_string(reason)));
      connections_.erase(cid);
    }
  for (auto& [id, invite] : room.invites) {
    invites_by_hash_.erase(invite.hash);
    ended.sessions.insert(ended.sessions.end(), invite.sessions.begin(), invite.sessions.end());
  }
  out.ended.push_back(std::move(ended));
  rooms_.erase(it);
  update_gauges_locked();
}

// Invites are the owner's: an admin may see and close any room, but a link to a child is made by the teacher
// who opened the room for them.
std::expected<NewInvite, RoomError> RoomHub::invite(std::int64_t room_id, const Identity& who, std::string_view as) {
  std::lock_guard lock(mutex_);
  const auto it = rooms_.find(room_id);
  if (it == rooms_.end() || !it->second->owns(who))
    return std::unexpected(RoomError{RoomError::Kind::not_found, fmt::format("room {}: no such room of yours", room_id)});
  if (as != "child" && as != "parent") return std::unexpected(RoomError{RoomError::Kind::bad_input, "as: 'child' or 'parent' is required"});
  Room& room = *it->second;
  if (room.invites.size() >= kMaxInvitesPerRoom)
    return std::unexpected(
        RoomError{RoomError::Kind::full, fmt::format("invites: a room holds at most {}; revoke one first", kMaxInvitesPerRoom)});
  NewInvite made;
  made.token = auth::new_token();
  made.invite = InviteInfo{next_id_locked(), std::string(as), now_ms_() / 1000, false};
  Room::Invite& stored = room.invites[made.invite.id];
  stored.info = made.invite;
  stored.hash = auth::token_hash(made.token);
  invites_by_hash_[stored.hash] = {room_id, made.invite.id};
  return made;
}

bool RoomHub::revoke(std::int64_t room_id, std::int64_t invite_id, const Identity& who) {
  Outbox out;
  {
    std::lock_guard lock(mutex_);
    const auto it = rooms_.find(room_id);
    if (it == rooms_.end() || !it->second->owns(who)) return false;
    Room& room = *it->second;
    const auto inv = room.invites.find(invite_id);
    if (inv == room.invites.end()) return false;
    const Text closed = text_of({{"type", "closed"}, {"reason", to_string(CloseReason::revoked)}});
    for (auto m = room.members.begin(); m != room.members.end();) {
      if (m->second.invite_id != invite_id) {
        ++m;
        continue;
      }
      for (auto& [cid, c] : m->second.connections) {
        out.send(c, closed);
        out.close(c, kCloseNormal, std::string(to_string(CloseReason::revoked)));
        connections_.erase(cid);
      }
      m = room.members.erase(m);
    }
    invites_by_hash_.erase(inv->second.hash);
    out.ended.push_back(Ended{room_id, invite_id, CloseReason::revoked, who.user_id, room.info.child_id, std::move(inv->second.sessions)});
    room.invites.erase(inv);
    presence_locked(room, out, false);
    update_gauges_locked();
    post_locked(out);
  }
  finish(out);
  return true;
}

std::optional<InviteTarget> RoomHub::find_invite(std::string_view token) const {
  if (token.size() != auth::kTokenLength) return std::nullopt;
  std::lock_guard lock(mutex_);
  const auto found = invites_by_hash_.find(auth::token_hash(token));
  if (found == invites_by_hash_.end()) return std::nullopt;
  const auto& [room_id, invite_id] = found->second;
  const Room& room = *rooms_.at(room_id);
  return InviteTarget{room_id, invite_id, room.info.child_id, room.invites.at(invite_id).info.as, room.described()};
}

std::expected<void, RoomError> RoomHub::attach_session(std::int64_t invite_id, const InviteSession& session) {
  std::lock_guard lock(mutex_);
  for (auto& [id, room] : rooms_)
    if (auto inv = room->invites.find(invite_id); inv != room->invites.end()) {
      if (inv->second.sessions.size() >= kMaxSessionsPerInvite)
        return std::unexpected(RoomError{
            RoomError::Kind::full,
            fmt::format("invite: {} devices have joined with this link, the most it admits; ask for a new one", kMaxSessionsPerInvite)});
      inv->second.sessions.push_back(session);
      inv->second.info.joined = true;
      return {};
    }
  return std::unexpected(RoomError{RoomError::Kind::not_found, "invite: revoked, or its room has closed"});
}

std::expected<ConnectionId, std::uint16_t> RoomHub::connect(std::int64_t room_id, const Identity& who,
                                                            std::shared_ptr<Connection> connection) {
  Outbox out;
  ConnectionId id = 0;
  {
    std::lock_guard lock(mutex_);
    if (closing_) return std::unexpected(kCloseGoingAway);
    const auto it = rooms_.find(room_id);
    if (it == rooms_.end()) return std::unexpected(kCloseNotFound);
    Room& room = *it->second;
    if (!room.admits(who)) return std::unexpected(kCloseForbidden);
    // One member per person: the owner's tabs share one, as do the devices of one invite.
    const bool owner = room.owns(who);
    const Room::Invite* invite = owner ? nullptr : room.invite_of_session(who);
    const std::int64_t invite_id = invite ? invite->info.id : 0;
    auto m = std::find_if(room.members.begin(), room.members.end(), [&](const auto& entry) {
      return invite_id ? entry.second.invite_id == invite_id : entry.second.user_id == who.user_id && entry.second.invite_id == 0;
    });
    // The owner is always admitted: no follower's sockets can lock the teacher out of their own room.
    if (!owner && (room.connection_count() >= kMaxConnectionsPerRoom ||
                   (m != room.members.end() && m->second.connections.size() >= kMaxConnectionsPerMember)))
      return std::unexpected(kCloseForbidden);
    if (m == room.members.end()) {
      Room::Member& fresh = room.members[++room.last_member];
      fresh.id = room.last_member;
      fresh.user_id = who.user_id;
      fresh.invite_id = invite_id;
      fresh.as = invite ? invite->info.as : "admin";
      fresh.name = !invite ? who.name : invite->info.as == "child" ? room.info.child_pseudonym : "parent";
      m = room.members.find(fresh.id);
    }
    Room::Member& member = m->second;
    id = ++last_connection_;
    member.connections[id] = connection;
    connections_[id] = Channel{room_id, member.id, LiveSession{who.session_id, who.session_hash, false}};
    if (owner && invite_id == 0) room.owner_away_since_ms = -1;
    const std::int64_t now = now_ms_();
    const json welcome = {{"type", "welcome"},
                          {"you", {{"member", member.id}, {"name", member.name}, {"as", member.as}}},
                          {"room", room_json(room.described(), room.manages(who) && invite_id == 0)},
                          {"state", state_json(room.state)},
                          {"members", room.members_json()},
                          {"chat", json(room.chat)},
                          {"server_ms", now}};
    out.send(connection, text_of(welcome));
    presence_locked(room, out, false);
    update_gauges_locked();
    post_locked(out);
  }
  finish(out);
  return id;
}

// A message's context for its handler: who sent it, over which connection, in which room, and when.
struct RoomHub::Received {
  std::map<std::int64_t, std::unique_ptr<Room>>::iterator room_it;
  Room& room;
  Room::Member& member;
  Channel& channel;
  ConnectionId id = 0;
  std::weak_ptr<Connection> self;
  std::int64_t now_ms = 0;
  Outbox& out;

  void reply(const json& j) { out.send(self, text_of(j)); }
};

void RoomHub::receive(ConnectionId id, std::string_view text) {
  using Handler = void (RoomHub::*)(Received&, const json&);
  static constexpr std::pair<std::string_view, Handler> kHandlers[] = {{"ping", &RoomHub::on_ping_locked},
                                                                       {"control", &RoomHub::on_control_locked},
                                                                       {"chat", &RoomHub::on_chat_locked},
                                                                       {"report", &RoomHub::on_report_locked},
                                                                       {"leave", &RoomHub::on_leave_locked}};
  Outbox out;
  {
    std::lock_guard lock(mutex_);
    const auto where = connections_.find(id);
    if (where == connections_.end()) return;  // closed meanwhile
    const auto it = rooms_.find(where->second.room_id);
    Room::Member& member = it->second->members.at(where->second.member);
    Received r{it, *it->second, member, where->second, id, member.connections.at(id), now_ms_(), out};

    json m;
    if (!http::find_nesting_over(text, kMaxMessageDepth)) m = json::parse(text, nullptr, false);
    if (m.is_discarded() || !m.is_object() || !m.contains("type") || !m["type"].is_string()) {
      r.reply(error_message("bad_message", "a message is a JSON object with a string 'type', nested at most 4 deep"));
    } else {
      const std::string& type = m["type"].get_ref<const std::string&>();
      const auto handler = std::find_if(std::begin(kHandlers), std::end(kHandlers), [&](const auto& h) { return h.first == type; });
      if (handler == std::end(kHandlers))
        r.reply(error_message("bad_message", fmt::format("unknown message type '{}'", type.substr(0, 32))));
      else
        (this->*handler->second)(r, m);
    }
    post_locked(out);
  }
  finish(out);
}

// {type: ping, t}: answered at once with the client's t and the server's clock, for the client's offset estimate.
void RoomHub::on_ping_locked(Received& r, const json& m) {
  if (!m.contains("t") || !m["t"].is_number())
    return r.reply(error_message("bad_message", "ping: 't' (the client's clock, ms) must be a number"));
  r.reply({{"type", "pong"}, {"t", m["t"]}, {"server_ms", r.now_ms}});
}

// {type: control, ...}: the owner's change of the shared state, broadcast to the room.
void RoomHub::on_control_locked(Received& r, const json& m) {
  if (!r.room.is_owner(r.member)) return r.reply(error_message("not_owner", "control: only the teacher who opened the room drives it"));
  if (auto applied = apply_control(r.room.state, m, r.now_ms); !applied) return r.reply(error_message("bad_message", applied.error()));
  r.room.last_activity_ms = r.now_ms;
  r.channel.session.active = true;
  r.out.to_room(r.room, text_of({{"type", "state"}, {"state", state_json(r.room.state)}, {"server_ms", r.now_ms}}));
}

// {type: chat, text}: any member's line, kept in the room's history and broadcast, at most kChatPerSecond a second.
void RoomHub::on_chat_locked(Received& r, const json& m) {
  Room::Member& member = r.member;
  const std::size_t length =
      m.contains("text") && m["text"].is_string() ? text::utf8_code_points(m["text"].get_ref<const std::string&>()) : 0;
  while (!member.chat_ms.empty() && r.now_ms - member.chat_ms.front() >= 1000) member.chat_ms.pop_front();
  if (length < 1 || length > kMaxChatCodePoints)
    return r.reply(error_message("bad_message", fmt::format("chat: 'text' must be 1-{} characters", kMaxChatCodePoints)));
  // Not broadcast and not activity: a flood neither reaches the room nor keeps it from its idle close.
  if (member.chat_ms.size() >= kChatPerSecond)
    return r.reply(error_message("rate_limited", fmt::format("chat: at most {} messages a second", kChatPerSecond)));
  member.chat_ms.push_back(r.now_ms);
  const json said = {{"type", "chat"},
                     {"from", {{"member", member.id}, {"name", member.name}, {"as", member.as}}},
                     {"text", m["text"]},
                     {"at_ms", r.now_ms}};
  r.room.chat.push_back(said);
  if (r.room.chat.size() > kChatHistory) r.room.chat.pop_front();
  r.room.last_activity_ms = r.now_ms;
  r.channel.session.active = true;
  r.out.to_room(r.room, text_of(said));
}

// {type: report, frame}: the frame a member's player shows, passed on in presence.
void RoomHub::on_report_locked(Received& r, const json& m) {
  const json* f = m.contains("frame") ? &m["frame"] : nullptr;
  if (!f || !f->is_number_integer() || f->get<std::int64_t>() < 0)
    return r.reply(error_message("bad_message", "report: 'frame' must be an integer >= 0"));
  r.member.frame = f->get<std::int64_t>();
  presence_locked(r.room, r.out, false);
}

// {type: leave}: the owner's leave closes the room (teacher_left); anyone else's closes this connection alone.
void RoomHub::on_leave_locked(Received& r, const json&) {
  if (r.room.is_owner(r.member)) return close_locked(r.room_it, CloseReason::teacher_left, r.member.user_id, r.out);
  r.out.close(r.self, kCloseNormal, "left");
  drop_connection_locked(r.room, r.id, r.out);
}

// Forgets a connection (its close, if any, is the caller's): the owner's last one starts the grace.
void RoomHub::drop_connection_locked(Room& room, ConnectionId id, Outbox& out) {
  const auto where = connections_.find(id);
  if (where == connections_.end()) return;
  Room::Member& member = room.members.at(where->second.member);
  member.connections.erase(id);
  connections_.erase(where);
  if (room.is_owner(member) && member.connections.empty()) room.owner_away_since_ms = now_ms_();
  presence_locked(room, out, false);
  update_gauges_locked();
}

void RoomHub::disconnect(ConnectionId id) {
  Outbox out;
  {
    std::lock_guard lock(mutex_);
    const auto where = connections_.find(id);
    if (where == connections_.end()) return;
    drop_connection_locked(*rooms_.at(where->second.room_id), id, out);
    post_locked(out);
  }
  finish(out);
}

void RoomHub::presence_locked(Room& room, Outbox& out, bool force) {
  const std::int64_t now = now_ms_();
  if (!force && now - room.last_presence_ms < kPresenceInterval_ms) {
    room.presence_pending = true;  // tick() sends it once the interval has passed
    return;
  }
  room.presence_pending = false;
  room.last_presence_ms = now;
  out.to_room(room, text_of({{"type", "presence"}, {"members", room.members_json()}}));
}

void RoomHub::tick() {
  Outbox out;
  bool check = false;
  {
    std::lock_guard lock(mutex_);
    const std::int64_t now = now_ms_();
    for (auto it = rooms_.begin(); it != rooms_.end();) {
      Room& room = *it->second;
      auto next = std::next(it);
      if (room.owner_away_since_ms >= 0 && now - room.owner_away_since_ms >= options_.owner_grace_ms)
        close_locked(it, CloseReason::teacher_left, 0, out);
      else if (now - room.last_activity_ms >= options_.idle_ms)
        close_locked(it, CloseReason::idle, 0, out);
      else if (room.presence_pending && now - room.last_presence_ms >= kPresenceInterval_ms)
        presence_locked(room, out, true);
      it = next;
    }
    if (last_session_check_ms_ < 0) last_session_check_ms_ = now;
    if ((session_alive_ || room_may_continue_) && now - last_session_check_ms_ >= options_.session_check_ms) {
      last_session_check_ms_ = now;
      check = true;
    }
    post_locked(out);
  }
  finish(out);
  if (!check) return;
  check_sessions();
  check_rooms();
}

// As check_sessions: the store is asked outside the lock, and a room closed meanwhile is skipped.
void RoomHub::check_rooms() {
  std::function<bool(const RoomInfo&)> may_continue;
  std::vector<RoomInfo> open;
  {
    std::lock_guard lock(mutex_);
    may_continue = room_may_continue_;
    for (const auto& [id, room] : rooms_) open.push_back(room->info);
  }
  if (!may_continue) return;
  std::vector<std::int64_t> ended;
  for (const RoomInfo& info : open) {
    try {
      if (!may_continue(info)) ended.push_back(info.id);
    } catch (const std::exception& e) {  // a store that cannot answer closes no room
      spdlog::error("event=room_check_failed room={} error=\"{}\"", info.id, e.what());
    }
  }
  if (ended.empty()) return;
  Outbox out;
  {
    std::lock_guard lock(mutex_);
    for (std::int64_t id : ended)
      if (const auto it = rooms_.find(id); it != rooms_.end()) close_locked(it, CloseReason::closed, 0, out);
    post_locked(out);
  }
  finish(out);
}

// The store is asked outside the lock (the check takes db_mutex, which routes hold while calling the hub); a
// channel whose session ended meanwhile is closed with 4403, as a refused one is.
void RoomHub::check_sessions() {
  std::vector<std::pair<ConnectionId, LiveSession>> live;
  std::function<bool(const LiveSession&)> alive;
  {
    std::lock_guard lock(mutex_);
    alive = session_alive_;
    if (!alive) return;
    for (auto& [id, channel] : connections_) {
      live.emplace_back(id, channel.session);
      channel.session.active = false;
    }
  }
  if (!alive) return;
  // A session with several channels is asked once, and touched when any of them was active.
  std::map<std::string, LiveSession> sessions;
  for (const auto& [id, session] : live) {
    auto [at, fresh] = sessions.try_emplace(session.session_hash, session);
    at->second.active = at->second.active || session.active;
  }
  std::map<std::string, bool> verdicts;
  for (const auto& [hash, session] : sessions) {
    try {
      verdicts[hash] = alive(session);
    } catch (const std::exception& e) {  // a store that cannot answer ends nobody's channel
      spdlog::error("event=room_session_check_failed error=\"{}\"", e.what());
      verdicts[hash] = true;
    }
  }
  std::vector<ConnectionId> dead;
  for (const auto& [id, session] : live)
    if (!verdicts[session.session_hash]) dead.push_back(id);
  if (dead.empty()) return;
  Outbox out;
  {
    std::lock_guard lock(mutex_);
    for (ConnectionId id : dead) {
      const auto where = connections_.find(id);
      if (where == connections_.end()) continue;
      Room& room = *rooms_.at(where->second.room_id);
      out.close(room.members.at(where->second.member).connections.at(id), kCloseForbidden, "the session has ended; sign in again");
      drop_connection_locked(room, id, out);
    }
    post_locked(out);
  }
  finish(out);
}

void RoomHub::close_all() {
  Outbox out;
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    while (!rooms_.empty()) close_locked(rooms_.begin(), CloseReason::shutdown, 0, out);
    post_locked(out);
  }
  finish(out);
}

std::size_t RoomHub::room_count() const {
  std::lock_guard lock(mutex_);
  return rooms_.size();
}

void RoomHub::update_gauges_locked() {
  if (!metrics_) return;
  std::int64_t members = 0;
  for (const auto& [id, room] : rooms_)
    for (const auto& [mid, m] : room->members) members += m.connections.empty() ? 0 : 1;
  metrics_->rooms_open.store(static_cast<std::int64_t>(rooms_.size()), std::memory_order_relaxed);
  metrics_->room_members.store(members, std::memory_order_relaxed);
}

}  // namespace fayin::rooms
