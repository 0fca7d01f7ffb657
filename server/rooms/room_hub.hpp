#pragma once
// The tele-rehab rooms of docs/rooms.md as plain logic (no Beast): rooms, their owner and child, invites with
// tokens, members and their live connections, the shared state, chat, presence and the timers that close a
// room. The HTTP routes (api/room_routes.cpp) and the WebSocket sessions (rooms/room_session.cpp) call it;
// tests drive it with a fake clock and fake connections.
//
// Thread-safety: every public call takes the hub's mutex. Messages are built and handed to their connections
// under the lock, in the order they were made (Connection::send/close only post onto the connection's thread,
// so a welcome and the states after it reach a member in seq order); the Ended listener and the session check
// run after the lock is released, so they may call back into the hub. The listener runs on the thread of the
// call that closed the room; a caller holding a lock the listener takes (the server's db_mutex) must not call
// close, revoke, receive, disconnect, tick or close_all while holding it.
#include <cstdint>
#include <expected>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "auth/role.hpp"
#include "rooms/room_state.hpp"

namespace fayin::http {
class Metrics;
}

namespace fayin::rooms {

// Limits, named where they are enforced.
inline constexpr std::size_t kChatHistory = 50;  // chat messages a welcome carries
inline constexpr std::size_t kMaxChatCodePoints = 500;
inline constexpr std::int64_t kPresenceInterval_ms = 250;  // presence at most 4 times a second
inline constexpr std::int64_t kDefaultOwnerGrace_ms = 20'000;
inline constexpr std::int64_t kDefaultIdle_ms = 30 * 60'000;
inline constexpr std::size_t kMaxRooms = 1000;
inline constexpr std::size_t kMaxInvitesPerRoom = 20;
inline constexpr std::size_t kMaxConnectionsPerRoom = 64;       // the owner's are admitted beyond it
inline constexpr std::size_t kMaxConnectionsPerMember = 4;      // of one invite or one admin; the owner: any number
inline constexpr std::size_t kMaxSessionsPerInvite = 8;         // devices that joined with one link
inline constexpr std::size_t kChatPerSecond = 5;                // a member's chat messages; beyond: rate_limited
inline constexpr std::int64_t kDefaultSessionCheck_ms = 2'000;  // live channels' sessions re-checked this often
inline constexpr std::size_t kMaxMessageDepth = 4;              // JSON nesting of a client's message

// WebSocket close codes of the live channel.
inline constexpr std::uint16_t kCloseNormal = 1000;
inline constexpr std::uint16_t kCloseGoingAway = 1001;  // shutdown
inline constexpr std::uint16_t kCloseForbidden = 4403;  // the room does not admit this session, or it ended
inline constexpr std::uint16_t kCloseNotFound = 4404;   // no such room (or closed)

// Who a live session belongs to (resolved from the handshake's cookie by the server, never from the client).
struct Identity {
  std::int64_t user_id = 0;
  std::string name;
  auth::Role role = auth::Role::child;
  std::int64_t session_id = 0;
  // The hash of the session's token (auth::token_hash): sessions.id is reused by SQLite once a session is gone,
  // the hash never is, so an invite's sessions are known by both.
  std::string session_hash;
};

// A session an invite opened.
struct InviteSession {
  std::int64_t id = 0;
  std::string hash;
  bool operator==(const InviteSession&) const = default;
};

enum class CloseReason { teacher_left, closed, idle, revoked, shutdown };
std::string_view to_string(CloseReason reason);

struct InviteInfo {
  std::int64_t id = 0;
  std::string as;  // "child" or "parent"
  std::int64_t created_s = 0;
  bool joined = false;  // a session has been opened with it
};

struct RoomInfo {
  std::int64_t id = 0;
  std::int64_t owner_id = 0;
  std::string owner_name;
  std::int64_t child_id = 0;
  std::string child_pseudonym;
  std::int64_t opened_s = 0;
  std::vector<InviteInfo> invites;  // live ones
};

// {id, owner: {id, name}, child: {id, pseudonym}, opened_s, invites?}: invites for the owner and admins only.
nlohmann::json room_json(const RoomInfo& room, bool with_invites);

struct RoomError {
  enum class Kind { not_found, bad_input, full, closing };
  Kind kind = Kind::not_found;
  std::string message;
};

struct NewInvite {
  InviteInfo invite;
  std::string token;  // 256 random bits, base64url (auth::new_token): given to the owner once, kept only as its hash
};

// An invite a token names, for a join.
struct InviteTarget {
  std::int64_t room_id = 0;
  std::int64_t invite_id = 0;
  std::int64_t child_id = 0;
  std::string as;
  RoomInfo room;
};

// After a room closed or an invite was revoked: the sessions its invites opened, to be revoked in the store,
// and what to audit.
struct Ended {
  std::int64_t room_id = 0;
  std::int64_t invite_id = 0;  // 0: the whole room closed
  CloseReason reason = CloseReason::closed;
  std::int64_t actor_user_id = 0;  // 0: the server (idle, teacher gone, shutdown)
  std::int64_t child_user_id = 0;  // the room's child: every session of an invite is one of this user's
  std::vector<InviteSession> sessions;
};

// A live channel's session, for the periodic check that it still lives (a teacher who signed out elsewhere).
struct LiveSession {
  std::int64_t session_id = 0;
  std::string session_hash;
  bool active = false;  // a control or chat since the last check: the session is touched (kept from idling out)
};

// One live channel, as the hub sees it. Both calls come from any thread and must not block: the session
// queues and writes on its own thread.
class Connection {
 public:
  virtual ~Connection() = default;
  virtual void send(std::shared_ptr<const std::string> text) = 0;
  // Sends what is queued, then a close frame with code and reason; nothing is sent after it.
  virtual void close(std::uint16_t code, std::string_view reason) = 0;
};

using ConnectionId = std::uint64_t;

struct HubOptions {
  std::int64_t idle_ms = kDefaultIdle_ms;                   // no control or chat for this long closes the room
  std::int64_t owner_grace_ms = kDefaultOwnerGrace_ms;      // the owner without a connection this long closes it
  std::int64_t session_check_ms = kDefaultSessionCheck_ms;  // tick() re-checks the channels' sessions this often
};

class RoomHub {
 public:
  // now_ms: the server's clock, Unix ms (the state's anchor_ms and server_ms). metrics: rooms_open and
  // room_members are kept in it when given.
  RoomHub(HubOptions options, std::function<std::int64_t()> now_ms, http::Metrics* metrics = nullptr);
  ~RoomHub();
  RoomHub(const RoomHub&) = delete;
  RoomHub& operator=(const RoomHub&) = delete;

  // Told of every room closed and invite revoked, after the hub's lock is released. Set before use.
  void on_ended(std::function<void(const Ended&)> listener);
  // Asked by tick() every session_check_ms, outside the lock, whether each live channel's session still lives
  // (and to touch it when active); the channels of a dead one are closed with 4403. Unset: no check.
  void on_session_check(std::function<bool(const LiveSession&)> alive);
  // Asked at the same checks, outside the lock, whether each open room may go on: its child still exists and its
  // owner is still enabled. A room that may not is closed (reason closed, actor 0). Unset: no check.
  void on_room_check(std::function<bool(const RoomInfo&)> may_continue);

  // Over HTTP -------------------------------------------------------------------------------------------------
  // A room of owner for the child (who may reach the child is the caller's rule). full over kMaxRooms; closing
  // once close_all() has run.
  std::expected<RoomInfo, RoomError> open(const Identity& owner, std::int64_t child_id, std::string child_pseudonym);
  // The rooms owner opened (an admin: all), by id.
  std::vector<RoomInfo> list(const Identity& who) const;
  // The room when who may see it: its owner, an admin, or a session one of its invites opened.
  std::optional<RoomInfo> find(std::int64_t room_id, const Identity& who) const;
  bool may_manage(std::int64_t room_id, const Identity& who) const;  // owner or admin
  // Closes the room for its owner or an admin (reason closed): false when there is no such room for who.
  bool close(std::int64_t room_id, const Identity& who, CloseReason reason = CloseReason::closed);
  // A new invite for the owner; not_found for anyone else, bad_input for an `as` other than child/parent, full
  // over kMaxInvitesPerRoom.
  std::expected<NewInvite, RoomError> invite(std::int64_t room_id, const Identity& who, std::string_view as);
  // Revokes an invite of the owner's room: its link stops working, its members get `closed` (revoked) and its
  // sessions go to the listener. false when there is no such invite for who.
  bool revoke(std::int64_t room_id, std::int64_t invite_id, const Identity& who);
  // The live invite of token, or nullopt (unknown, revoked, or its room closed).
  std::optional<InviteTarget> find_invite(std::string_view token) const;
  // Records that the session was opened with the invite: the invite (not_found: gone meanwhile, the caller then
  // revokes the session; full: kMaxSessionsPerInvite have joined with it).
  std::expected<void, RoomError> attach_session(std::int64_t invite_id, const InviteSession& session);

  // The live channel ----------------------------------------------------------------------------------------
  // Admits connection to the room: its id, with the welcome sent to it; or the close code to refuse it with
  // (kCloseNotFound, kCloseForbidden).
  std::expected<ConnectionId, std::uint16_t> connect(std::int64_t room_id, const Identity& who, std::shared_ptr<Connection> connection);
  // A text message of a connection (ping, control, chat, report, leave); answers go to its connections.
  void receive(ConnectionId id, std::string_view text);
  // The connection's socket closed.
  void disconnect(ConnectionId id);

  // Timers: closes rooms idle or without their owner too long, sends presence held back by the 4/s limit, and
  // every session_check_ms closes the channels whose session ended. Called every few tens of ms (RoomTicker).
  void tick();
  // Closes every room (reason shutdown, close 1001) and refuses new rooms and connections.
  void close_all();

  std::size_t room_count() const;

 private:
  struct Room;
  struct Outbox;
  struct Received;  // a message's room, member, connection and clock, for its handler
  // The handlers of receive(), one per message type, called under the lock.
  void on_ping_locked(Received& r, const nlohmann::json& message);
  void on_control_locked(Received& r, const nlohmann::json& message);
  void on_chat_locked(Received& r, const nlohmann::json& message);
  void on_report_locked(Received& r, const nlohmann::json& message);
  void on_leave_locked(Received& r, const nlohmann::json& message);
  void post_locked(Outbox& out);
  void finish(Outbox& out);
  static void send_items(Outbox& out);
  void drop_connection_locked(Room& room, ConnectionId id, Outbox& out);
  void check_sessions();
  void check_rooms();
  void close_locked(std::map<std::int64_t, std::unique_ptr<Room>>::iterator it, CloseReason reason, std::int64_t actor, Outbox& out);
  void presence_locked(Room& room, Outbox& out, bool force);
  void update_gauges_locked();
  std::int64_t next_id_locked();

  const HubOptions options_;
  const std::function<std::int64_t()> now_ms_;
  http::Metrics* const metrics_;
  std::function<void(const Ended&)> listener_;
  std::function<bool(const LiveSession&)> session_alive_;
  std::function<bool(const RoomInfo&)> room_may_continue_;

  mutable std::mutex mutex_;
  std::map<std::int64_t, std::unique_ptr<Room>> rooms_;
  std::map<std::string, std::pair<std::int64_t, std::int64_t>> invites_by_hash_;  // token hash -> room, invite
  struct Channel {
    std::int64_t room_id = 0;
    int member = 0;
    LiveSession session;
  };
  std::map<ConnectionId, Channel> connections_;
  std::int64_t last_session_check_ms_ = -1;  // -1: the first tick starts the interval
  std::int64_t last_id_ = 0;
  ConnectionId last_connection_ = 0;
  bool closing_ = false;
};

}  // namespace fayin::rooms
