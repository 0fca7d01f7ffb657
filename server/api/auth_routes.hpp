#pragma once
// Sign-in, sessions, users and the audit log under /api/v1 (docs/accounts.md), and the check every other
// protected route uses: authorize(). No Beast, no libsodium here.
//
// The session travels in the cookie kSessionCookie: HttpOnly, Secure, SameSite=Strict, Path=/ (the
// __Host- prefix makes browsers refuse it from any other host or path). Browsers keep Secure cookies over plain
// HTTP only on loopback, so a clinic's server speaks TLS (--tls-cert, or a TLS proxy in front).
#include <expected>
#include <initializer_list>
#include <mutex>
#include <string>

#include "api/work_queue.hpp"
#include "auth/accounts.hpp"
#include "http/api.hpp"
#include "http/router.hpp"
#include "store/database.hpp"

namespace fayin::api {

inline constexpr std::string_view kSessionCookie = "__Host-fayin_session";

struct AuthServices {
  // Session checks, users, the audit log: quick statements, under db_mutex.
  store::Database& db;
  std::mutex& db_mutex;
  // Sign-in and password changes run argon2 (~0.1 s) on the work queue, on their own connection, so the
  // hash never holds db_mutex.
  store::Database& slow_db;
  std::mutex& slow_mutex;
  WorkQueue& work;
  // Failed sign-ins, codes and room joins, counted in memory (auth/failure_limiter.hpp): one for the server.
  auth::FailureLimiter& failures;
};

void add_auth_routes(http::Router& router, AuthServices services);

// Appends the failure limiter's reports whose window has ended by now_s (all: every open one, at shutdown) to
// the audit log, one entry per address, kind and window: (actor 0, login_failed, password | child_code |
// room_invite, 0, address, count), at the window's first attempt. Called with db_mutex held.
void append_failure_reports(store::Database& db, auth::FailureLimiter& failures, std::int64_t now_s, bool all = false);

// The session token of the request's cookie, empty when there is none.
std::string session_token(const http::ApiRequest& request);

// The Set-Cookie value that gives the client token for max_age_s (empty token, 0: clears it); sign-in and a
// room's join set it alike.
std::string session_cookie(std::string_view token, std::int64_t max_age_s);

// Whether a user who signed in with a one-time password may use the route before choosing a new password
// (only the session's own routes may).
enum class PendingPassword { refused, allowed };

// Whether a room-scoped session (one a room's invite opened, docs/rooms.md) may use the route: only the room
// page's routes allow it.
enum class RoomScope { refused, allowed };

// The request's live session when its user has one of the roles; else the response to send: 401 without a
// live session, 403 for another role, 403 password_change_required for a user still on a one-time
// password, and 403 room_session_only for a room-scoped session on a route that does not allow it.
std::expected<auth::Session, http::ApiResponse> authorize(const AuthServices& services, const http::ApiRequest& request,
                                                          std::initializer_list<auth::Role> roles,
                                                          PendingPassword pending = PendingPassword::refused,
                                                          RoomScope room = RoomScope::refused);

// authorize() for a session of any role (a child's player synthesizes too, a room's page follows the room).
std::expected<auth::Session, http::ApiResponse> authorize_any(const AuthServices& services, const http::ApiRequest& request,
                                                              RoomScope room = RoomScope::refused);

// authorize() for the roles of a route group, as session_route() (api/route_helpers.hpp) takes it: staff (admins
// and teachers), raters (whoever may rate a perception test: every staff role) and a child's own session.
using Authorizer = std::expected<auth::Session, http::ApiResponse> (*)(const AuthServices& services, const http::ApiRequest& request);
std::expected<auth::Session, http::ApiResponse> authorize_staff(const AuthServices& services, const http::ApiRequest& request);
std::expected<auth::Session, http::ApiResponse> authorize_rater(const AuthServices& services, const http::ApiRequest& request);
std::expected<auth::Session, http::ApiResponse> authorize_child(const AuthServices& services, const http::ApiRequest& request);

}  // namespace fayin::api
