#pragma once
// Tele-rehab rooms under /api/v1/rooms (docs/rooms.md): a teacher opens a room for one of their children (another
// teacher's child answers 404, like an id that does not exist), makes invite links and revokes them, and closes
// the room; anyone holding a link joins with it and gets a session of the room's child user, valid while the
// room and the invite live. Open, invite, revoke, join and close are audited (ids only). No Beast.
#include <memory>
#include <optional>

#include "api/auth_routes.hpp"
#include "http/router.hpp"
#include "rooms/room_hub.hpp"

namespace fayin::api {

struct RoomServices {
  // Session checks, the child's pseudonym, invited sessions and the audit log: statements on auth.db under
  // auth.db_mutex, never held while calling a hub method that may close (the hub's listener takes it).
  AuthServices auth;
  std::shared_ptr<rooms::RoomHub> hub;  // null: every room route answers 503
};

void add_room_routes(http::Router& router, RoomServices services);

// Who the live channel's handshake belongs to, from its Cookie (any role, room-scoped sessions too); else the
// answer that refuses the upgrade (401 without a live session).
std::expected<rooms::Identity, http::ApiResponse> room_identity(const AuthServices& services, const http::ApiRequest& handshake);

// Whether a live channel's session still lives (the hub's periodic check), touched when it was active; a store
// failure answers true (no channel is closed for it).
bool room_session_alive(const AuthServices& services, const rooms::LiveSession& live);
// Whether the room may stay open: its child is still in the store (not erased) and its owner is still enabled.
// A store that fails to answer keeps it open.
bool room_may_continue(const AuthServices& services, const rooms::RoomInfo& room);

// The hub's listener: revokes the sessions of a closed room's (or a revoked invite's) invites and audits a close
// the server or the owner's leave made (a DELETE is audited by its route, with the caller's address).
void end_room_sessions(const AuthServices& services, const rooms::Ended& ended);

}  // namespace fayin::api
