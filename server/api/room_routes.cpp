#include "api/room_routes.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>

#include "api/json_fields.hpp"
#include "api/route_helpers.hpp"
#include "auth/accounts.hpp"
#include "auth/token.hpp"
#include "records/records.hpp"

namespace fayin::api {
namespace {

using nlohmann::json;

// The session's identity for the hub, with its token's hash: an invite's sessions are known by id and hash.
rooms::Identity identity_of(const auth::Session& s, const ApiRequest& req) {
  return {s.user.id, s.user.name, s.user.role, s.id, auth::token_hash(session_token(req))};
}

ApiResponse no_room(std::string_view id) {
  return http::error_response(404, "not_found", fmt::format("room '{}': no such room", id.substr(0, 32)));
}

ApiResponse room_error(const rooms::RoomError& e) {
  using Kind = rooms::RoomError::Kind;
  switch (e.kind) {
    case Kind::not_found: return http::error_response(404, "not_found", e.message);
    case Kind::bad_input: return http::error_response(422, "invalid_request", e.message);
    case Kind::full: return http::error_response(409, "conflict", e.message);
    case Kind::closing: break;
  }
  return http::error_response(503, "shutting_down", e.message);
}

class RoomHandlers {
 public:
  explicit RoomHandlers(RoomServices s) : s_(std::move(s)) {}

  // GET /rooms: the caller's open rooms (an admin's: all).
  void list(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    json out = json::array();
    for (const rooms::RoomInfo& r : s_.hub->list(identity_of(*session, req))) out.push_back(rooms::room_json(r, true));
    respond(private_json(200, {{"rooms", std::move(out)}}));
  }

  // POST /rooms {child}: a room for a child the caller reaches (an admin: any; a teacher: their own).
  void open(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    if (!body->is_object()) return respond(http::error_response(422, "invalid_request", "body: a JSON object {child} is required"));
    for (const auto& [key, value] : body->items())
      if (key != "child")
        return respond(http::error_response(422, "invalid_request", fmt::format("body: unknown field '{}'", key.substr(0, 64))));
    const auto it = body->find("child");
    if (it == body->end() || !it->is_number_integer() || it->get<std::int64_t>() < 1 ||
        (it->is_number_unsigned() && it->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())))
      return respond(http::error_response(422, "invalid_request", "child: a child id (an integer >= 1) is required"));
    const std::int64_t child_id = it->get<std::int64_t>();
    std::lock_guard lock(s_.auth.db_mutex);
    records::Records store(s_.auth.db);
    const auto no_child = [&] { return http::error_response(404, "not_found", fmt::format("child {}: no such id", child_id)); };
    if (session->user.role == auth::Role::teacher) {
      auto mine = store.is_teacher_of(session->user.id, child_id);
      if (!mine && mine.error().kind != records::RecordsError::Kind::not_found)
        return respond(http::error_response(500, "store_failed", mine.error().message));
      if (!mine || !*mine) return respond(no_child());
    }
    auto child = store.child(child_id);
    if (!child && child.error().kind == records::RecordsError::Kind::not_found) return respond(no_child());
    if (!child) return respond(http::error_response(500, "store_failed", child.error().message));
    auto opened = s_.hub->open(identity_of(*session, req), child->id, child->pseudonym);  // opening never closes: no listener
    if (!opened) return respond(room_error(opened.error()));
    audit(s_.auth.db, session->user.id, "open", "room", opened->id, req.remote_address);
    respond(created(fmt::format("/api/v1/rooms/{}", opened->id), {{"room", rooms::room_json(*opened, true)}}));
  }

  // GET /rooms/{id}: for its owner, an admin or a session one of its invites opened.
  void room(const ApiRequest& req, Respond respond) {
    auto session = authorize_any(s_.auth, req, RoomScope::allowed);
    if (!session) return respond(session.error());
    const auto id = room_id(req);
    if (!id) return respond(id.error());
    const rooms::Identity who = identity_of(*session, req);
    auto found = s_.hub->find(*id, who);
    if (!found) return respond(no_room(req.params.at("id")));
    respond(private_json(200, {{"room", rooms::room_json(*found, s_.hub->may_manage(*id, who))}}));
  }

  // DELETE /rooms/{id}: the owner or an admin closes it; its members are told `closed`.
  void close(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    const auto id = room_id(req);
    if (!id) return respond(id.error());
    if (!s_.hub->close(*id, identity_of(*session, req))) return respond(no_room(req.params.at("id")));
    std::lock_guard lock(s_.auth.db_mutex);
    audit(s_.auth.db, session->user.id, "close", "room", *id, req.remote_address);
    respond(no_content());
  }

  // POST /rooms/{id}/invites {as}: a link for the child or a parent; the token is shown once. The owner's only
  // (the hub's one check): an admin may close any room but not invite into another teacher's.
  void invite(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    const auto id = room_id(req);
    if (!id) return respond(id.error());
    auto body = string_fields(req, {"as"});
    if (!body) return respond(body.error());
    auto made = s_.hub->invite(*id, identity_of(*session, req), (*body)["as"].get<std::string>());
    if (!made) return respond(room_error(made.error()));
    {
      std::lock_guard lock(s_.auth.db_mutex);
      audit(s_.auth.db, session->user.id, "invite", "room_invite", made->invite.id, req.remote_address);
    }
    respond(private_json(201, {{"invite", {{"id", made->invite.id}, {"as", made->invite.as}, {"created_s", made->invite.created_s}}},
                               {"token", made->token},
                               {"link", "/room.html#invite=" + made->token}}));
  }

  // DELETE /rooms/{id}/invites/{invite}: the link stops working and its sessions end (the hub's listener).
  void revoke(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    const auto id = room_id(req);
    const auto invite = api::path_id(req, "invite", "invite");
    if (!id || !invite || !s_.hub->revoke(*id, *invite, identity_of(*session, req)))
      return respond(http::error_response(404, "not_found",
                                          fmt::format("invite '{}' of room '{}': no such invite", req.params.at("invite").substr(0, 32),
                                                      req.params.at("id").substr(0, 32))));
    std::lock_guard lock(s_.auth.db_mutex);
    audit(s_.auth.db, session->user.id, "revoke", "room_invite", *invite, req.remote_address);
    respond(no_content());
  }

  // POST /rooms/join {token}: no session needed. A room-scoped session of the room's child user and its cookie,
  // as a child code's sign-in sets it. Every join counts against the address like a wrong child code (a good
  // token too: an address cannot open sessions without end); at most kMaxSessionsPerInvite per invite.
  void join(const ApiRequest& req, Respond respond) {
    auto body = string_fields(req, {"token"});
    if (!body) return respond(body.error());
    const std::string token = (*body)["token"].get<std::string>();
    const std::int64_t now = now_s();
    std::lock_guard lock(s_.auth.db_mutex);
    auth::Accounts accounts(s_.auth.db, &s_.auth.failures);
    // Failed and refused joins are audited by window, with their count, not one by one (api/auth_routes.hpp).
    append_failure_reports(s_.auth.db, s_.auth.failures, now);
    if (auto ok = accounts.check_invite_rate(req.remote_address, now); !ok) return respond(auth_error(ok.error()));
    const auto target = s_.hub->find_invite(token);
    std::optional<auth::NewSession> opened;
    if (target) {
      auto session = accounts.open_invited_session(target->child_id, req.remote_address, now);
      if (!session && session.error().kind != auth::AuthError::Kind::bad_input) return respond(auth_error(session.error()));
      if (session) opened = std::move(*session);
    }
    // The invite may have been revoked (or its room closed) since it was found, or be at its device limit: the
    // session must not outlive it.
    if (opened) {
      auto attached = s_.hub->attach_session(target->invite_id, rooms::InviteSession{opened->session.id, auth::token_hash(opened->token)});
      if (!attached) {
        (void)accounts.revoke(opened->token);
        opened.reset();
        if (attached.error().kind == rooms::RoomError::Kind::full) return respond(room_error(attached.error()));
      }
    }
    if (!opened) {
      // Only a failed join counts against the address (as a wrong child code does): successful ones are bounded
      // by the devices an invite admits, and counting them would lock a clinic's shared address out of child
      // sign-in after a few rooms.
      if (auto recorded = accounts.record_invite_failure(req.remote_address, now); !recorded) return respond(auth_error(recorded.error()));
      return respond(http::error_response(404, "invite_not_found", "invite: unknown, revoked, or its room has closed"));
    }
    audit(s_.auth.db, target->child_id, "join", "room", target->room_id, req.remote_address);
    ApiResponse r = private_json(200, {{"room", rooms::room_json(target->room, false)}, {"as", target->as}});
    r.headers.emplace_back("Set-Cookie", session_cookie(opened->token, opened->session.absolute_expires_s - now));
    respond(std::move(r));
  }

 private:
  std::expected<auth::Session, ApiResponse> staff(const ApiRequest& req) { return authorize_staff(s_.auth, req); }
  static std::expected<std::int64_t, ApiResponse> room_id(const ApiRequest& req) { return api::path_id(req, "id", "room"); }

  RoomServices s_;
};

}  // namespace

void add_room_routes(http::Router& router, RoomServices services) {
  using H = RoomHandlers;
  const bool enabled = services.hub != nullptr;
  auto h = std::make_shared<H>(std::move(services));
  // Every answer, errors included, is no-store: a room's answers name its child and its links.
  const auto add = route_adder(router, [h, enabled](void (H::*fn)(const ApiRequest&, Respond)) {
    return private_answers([enabled, handler = bind_member(h, fn)](const ApiRequest& r, Respond respond) {
      if (!enabled) return respond(http::error_response(503, "rooms_unavailable", "rooms: this server runs without a room hub"));
      handler(r, std::move(respond));
    });
  });
  add("GET", "/api/v1/rooms", "The caller's open rooms (an admin's: all)", &H::list);
  add("POST", "/api/v1/rooms", "Open a tele-rehab room for a child", &H::open);
  add("POST", "/api/v1/rooms/join", "Join a room with an invite link's token", &H::join);
  add("GET", "/api/v1/rooms/{id}", "One open room", &H::room);
  add("DELETE", "/api/v1/rooms/{id}", "Close a room", &H::close);
  add("POST", "/api/v1/rooms/{id}/invites", "Make an invite link for the child or a parent", &H::invite);
  add("DELETE", "/api/v1/rooms/{id}/invites/{invite}", "Revoke an invite link and sign its sessions out", &H::revoke);
}

std::expected<rooms::Identity, ApiResponse> room_identity(const AuthServices& services, const ApiRequest& handshake) {
  auto session = authorize_any(services, handshake, RoomScope::allowed);
  if (!session) return std::unexpected(std::move(session.error()));
  return identity_of(*session, handshake);
}

bool room_session_alive(const AuthServices& services, const rooms::LiveSession& live) {
  std::lock_guard lock(services.db_mutex);
  auto session = auth::Accounts(services.db).session_by_hash(live.session_hash, now_s(), live.active);
  if (!session) {  // the store failed: no channel is closed for it
    spdlog::error("event=room_session_check_failed error=\"{}\"", session.error().message);
    return true;
  }
  return *session && (*session)->id == live.session_id;
}

bool room_may_continue(const AuthServices& services, const rooms::RoomInfo& room) {
  std::lock_guard lock(services.db_mutex);
  auto owner = auth::Accounts(services.db).user(room.owner_id);
  if (!owner) return owner.error().kind != auth::AuthError::Kind::not_found;
  if (owner->disabled) return false;
  auto child = records::Records(services.db).child(room.child_id);
  if (!child) return child.error().kind != records::RecordsError::Kind::not_found;
  return true;
}

void end_room_sessions(const AuthServices& services, const rooms::Ended& ended) {
  std::lock_guard lock(services.db_mutex);
  std::vector<std::string> hashes;
  for (const rooms::InviteSession& s : ended.sessions) hashes.push_back(s.hash);
  if (!hashes.empty())
    if (auto revoked = auth::Accounts(services.db).revoke_sessions(hashes); !revoked)
      spdlog::error("event=room_sessions_not_revoked room={} invite={} count={} error=\"{}\"", ended.room_id, ended.invite_id,
                    hashes.size(), revoked.error().message);
  // A DELETE of the room or of an invite is audited by its route, with the caller's address.
  if (ended.invite_id == 0 && ended.reason != rooms::CloseReason::closed)
    audit(services.db, ended.actor_user_id, "close", "room", ended.room_id, "");
}

}  // namespace fayin::api
