#include "api/auth_routes.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>

#include "api/route_helpers.hpp"
#include "api/to_json.hpp"
#include "auth/audit.hpp"
#include "http/json_body.hpp"

// What the API shows of users and audit entries: their fields as they are, a role by its name.
namespace fayin::auth {

inline void to_json(nlohmann::json& j, Role role) { j = to_string(role); }

FAYIN_TO_JSON(User, id, name, role, disabled, created_s, must_change_password)
FAYIN_TO_JSON(AuditEntry, id, at_s, actor_user_id, action, object_kind, object_id, address, count)

}  // namespace fayin::auth

namespace fayin::api {
namespace {

using nlohmann::json;

json session_json(const auth::Session& s) {
  return {{"user", s.user},
          {"session", {{"created_s", s.created_s}, {"idle_expires_s", s.idle_expires_s}, {"absolute_expires_s", s.absolute_expires_s}}}};
}

}  // namespace

std::string session_cookie(std::string_view token, std::int64_t max_age_s) {
  return fmt::format("{}={}; Path=/; Max-Age={}; HttpOnly; Secure; SameSite=Strict", kSessionCookie, token, max_age_s);
}

namespace {

class AuthHandlers {
 public:
  explicit AuthHandlers(AuthServices s) : s_(s) {}

  // POST /session {name, password}: argon2 on the work queue; the cookie carries the token.
  void login(const ApiRequest& req, Respond respond) {
    auto body = string_fields(req, {"name", "password"});
    if (!body) return respond(body.error());
    run_slow(std::move(respond), [this, name = (*body)["name"].get<std::string>(), password = (*body)["password"].get<std::string>(),
                                  address = req.remote_address, previous = session_token(req)]() {
      std::expected<auth::NewSession, auth::AuthError> opened = [&] {
        std::lock_guard lock(s_.slow_mutex);
        return auth::Accounts(s_.slow_db, &s_.failures).login(name, password, address, now_s());
      }();
      return signed_in(std::move(opened), address, previous);
    });
  }

  // POST /session/child {code}: a child's device, with the code its teacher gave.
  void child_login(const ApiRequest& req, Respond respond) {
    auto body = string_fields(req, {"code"});
    if (!body) return respond(body.error());
    std::expected<auth::NewSession, auth::AuthError> opened = [&] {
      std::lock_guard lock(s_.db_mutex);
      return auth::Accounts(s_.db, &s_.failures).redeem_child_code((*body)["code"].get<std::string>(), req.remote_address, now_s());
    }();
    respond(signed_in(std::move(opened), req.remote_address, session_token(req)));
  }

  void current(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_, req, {auth::Role::admin, auth::Role::teacher, auth::Role::rater, auth::Role::child},
                             PendingPassword::allowed, RoomScope::allowed);
    if (!session) return respond(session.error());
    respond(private_json(200, session_json(*session)));
  }

  // DELETE /session: revokes the session on the server and clears the cookie; 204 even without one.
  void logout(const ApiRequest& req, Respond respond) {
    const std::string token = session_token(req);
    if (!token.empty()) {
      std::lock_guard lock(s_.db_mutex);
      auth::Accounts accounts(s_.db);
      if (auto session = accounts.session(token, now_s()); session && *session) {
        audit(s_.db, (*session)->user.id, "logout", "session", (*session)->id, req.remote_address);
        (void)accounts.revoke(token);
      }
    }
    ApiResponse r = no_content();
    r.headers.emplace_back("Set-Cookie", session_cookie("", 0));
    r.headers.emplace_back("Cache-Control", "no-store");
    respond(std::move(r));
  }

  // PUT /session/password {password, new_password}: the current password again (argon2), then the new one;
  // every other session of the user is revoked.
  void change_password(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_, req, {auth::Role::admin, auth::Role::teacher, auth::Role::rater}, PendingPassword::allowed);
    if (!session) return respond(session.error());
    auto body = string_fields(req, {"password", "new_password"});
    if (!body) return respond(body.error());
    run_slow(std::move(respond),
             [this, user = session->user, keep = session->id, address = req.remote_address,
              password = (*body)["password"].get<std::string>(), fresh = (*body)["new_password"].get<std::string>()]() -> ApiResponse {
               std::lock_guard lock(s_.slow_mutex);
               auth::Accounts accounts(s_.slow_db, &s_.failures);
               // A one-time password (or any) replaced by itself would stay known to whoever saw it.
               if (fresh == password)
                 return http::error_response(422, "invalid_request", "new_password: must differ from the current password");
               // login() checks the password with the same rate limits as signing in; its session is not wanted.
               auto check = accounts.login(user.name, password, address, now_s());
               if (!check) {
                 if (check.error().kind != auth::AuthError::Kind::bad_credentials) return auth_error(check.error());
                 std::lock_guard db_lock(s_.db_mutex);
                 audit(s_.db, user.id, "login_failed", "user", user.id, address);
                 // 403, not 401: the session is fine, the password typed is not.
                 return http::error_response(403, "wrong_password", "password: the current password is wrong");
               }
               (void)accounts.revoke(check->token);
               if (auto changed = accounts.set_password(user.id, fresh, keep); !changed) return auth_error(changed.error());
               auto updated = accounts.user(user.id);
               if (!updated) return auth_error(updated.error());
               std::lock_guard db_lock(s_.db_mutex);
               audit(s_.db, user.id, "change_password", "user", user.id, address);
               return private_json(200, {{"user", *updated}});
             });
  }

  void list_users(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_, req, {auth::Role::admin});
    if (!session) return respond(session.error());
    std::lock_guard lock(s_.db_mutex);
    auto users = auth::Accounts(s_.db).list_users();
    if (!users) return respond(auth_error(users.error()));
    respond(private_json(200, {{"users", *users}}));
  }

  // POST /users {name, role}: a staff user with a one-time password, shown in this answer only.
  void add_user(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_, req, {auth::Role::admin});
    if (!session) return respond(session.error());
    auto body = string_fields(req, {"name", "role"});
    if (!body) return respond(body.error());
    const auto role = auth::parse_role((*body)["role"].get<std::string>());
    if (!role || *role == auth::Role::child)
      return respond(http::error_response(422, "invalid_request", "role: one of admin, teacher, rater is required"));
    std::lock_guard lock(s_.db_mutex);
    auto made = audited(
        s_.db, audit_as(*session, req, "create", "user"), [](const auto& user_and_password) { return user_and_password.first.id; },
        [&] { return auth::Accounts(s_.db).add_user_with_one_time_password((*body)["name"].get<std::string>(), *role, now_s()); },
        auth_error);
    if (!made) return respond(made.error());
    respond(private_json(201, {{"user", made->first}, {"one_time_password", made->second}}));
  }

  // PATCH /users/{id} {disabled}: disabling signs the user out everywhere.
  void update_user(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_, req, {auth::Role::admin});
    if (!session) return respond(session.error());
    auto id = user_id(req);
    if (!id) return respond(id.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    if (!body->is_object() || body->size() != 1 || !body->contains("disabled") || !(*body)["disabled"].is_boolean())
      return respond(http::error_response(422, "invalid_request", "body: exactly {\"disabled\": true|false} is expected"));
    std::lock_guard lock(s_.db_mutex);
    auth::Accounts accounts(s_.db);
    const bool disabled = (*body)["disabled"].get<bool>();
    auto done = audited(
        s_.db, audit_as(*session, req, disabled ? "disable" : "enable", "user"), *id, [&] { return accounts.set_disabled(*id, disabled); },
        auth_error);
    if (!done) return respond(done.error());
    auto updated = accounts.user(*id);
    if (!updated) return respond(auth_error(updated.error()));
    respond(private_json(200, {{"user", *updated}}));
  }

  // GET /audit?limit=&before=: newest first, ids only.
  void audit_log(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_, req, {auth::Role::admin});
    if (!session) return respond(session.error());
    int limit = 100;
    std::int64_t before = 0;
    const auto integer = [&](const char* key, auto& value) {
      const auto it = req.query.find(key);
      return it == req.query.end() || parse_integer(it->second, value);
    };
    auth::AuditFilter filter;
    if (!integer("limit", limit) || !integer("before", before) || !integer("actor", filter.actor_user_id) ||
        !integer("from", filter.from_s) || !integer("to", filter.to_s))
      return respond(http::error_response(400, "bad_query", "limit, before, actor, from and to: integers are expected"));
    if (limit < 1 || limit > auth::kMaxAuditPage || before < 0 || filter.actor_user_id < -1 || filter.from_s < 0 || filter.to_s < 0)
      return respond(http::error_response(
          400, "bad_query", fmt::format("limit: 1-{}; before, actor, from, to: >= 0 (actor -1: anyone)", auth::kMaxAuditPage)));
    if (const auto it = req.query.find("action"); it != req.query.end()) filter.action = it->second;
    std::lock_guard lock(s_.db_mutex);
    // The log an admin reads holds every failed sign-in until now: the windows still open are audited first
    // (with their counts so far; a later failure from the same address opens a new window).
    append_failure_reports(s_.db, s_.failures, now_s(), /*all=*/true);
    auto entries = auth::AuditLog(s_.db).list(limit, before, filter);
    if (!entries) return respond(auth_error(entries.error()));
    respond(private_json(200, {{"entries", *entries}}));
  }

 private:
  // A sign-in's answer: the user and the cookie, or the refusal; a success audited at once, failures by window. A session the browser
  // still held (previous, its cookie's token) is revoked once the new one is open: the cookie is replaced, and a
  // session nobody holds any more must not keep a stream or a room channel open.
  ApiResponse signed_in(std::expected<auth::NewSession, auth::AuthError> opened, const std::string& address, const std::string& previous) {
    std::lock_guard lock(s_.db_mutex);
    // A failure is not audited one by one (anyone could make the server write as fast as it answers): the
    // limiter counts it, and its address's window is audited once, with the count, when the window has ended.
    append_failure_reports(s_.db, s_.failures, now_s());
    if (!opened) return auth_error(opened.error());
    const auth::Session& session = opened->session;
    if (!previous.empty()) {
      auth::Accounts accounts(s_.db);
      if (auto old = accounts.session(previous, now_s()); old && *old) {
        audit(s_.db, (*old)->user.id, "logout", "session", (*old)->id, address);
        (void)accounts.revoke(previous);
      }
    }
    audit(s_.db, session.user.id, "login", "session", session.id, address);
    ApiResponse r = private_json(201, session_json(session));
    r.headers.emplace_back("Set-Cookie", session_cookie(opened->token, session.absolute_expires_s - now_s()));
    return r;
  }

  template <typename Job>
  void run_slow(Respond respond, Job job) {
    auto shared = std::make_shared<Respond>(std::move(respond));
    const bool taken = s_.work.post([shared, job = std::move(job)]() mutable { (*shared)(job()); });
    if (!taken) (*shared)(http::error_response(503, "busy", "sign-in: the work queue is full; try again shortly"));
  }

  static std::expected<std::int64_t, ApiResponse> user_id(const ApiRequest& req) {
    std::int64_t id = 0;
    if (!parse_integer(req.params.at("id"), id) || id < 0)
      return std::unexpected(http::error_response(404, "not_found", "user: no such id"));
    return id;
  }

  AuthServices s_;
};

}  // namespace

std::string session_token(const ApiRequest& request) {
  // Cookie: a=1; __Host-fayin_session=TOKEN; b=2
  std::string_view rest = request.cookie;
  while (!rest.empty()) {
    const auto semi = rest.find(';');
    std::string_view pair = rest.substr(0, semi);
    rest = semi == std::string_view::npos ? std::string_view{} : rest.substr(semi + 1);
    while (!pair.empty() && pair.front() == ' ') pair.remove_prefix(1);
    if (pair.starts_with(kSessionCookie) && pair.size() > kSessionCookie.size() && pair[kSessionCookie.size()] == '=')
      return std::string(pair.substr(kSessionCookie.size() + 1));
  }
  return {};
}

std::expected<auth::Session, ApiResponse> authorize(const AuthServices& services, const ApiRequest& request,
                                                    std::initializer_list<auth::Role> roles, PendingPassword pending, RoomScope room) {
  const std::string token = session_token(request);
  if (token.empty()) return std::unexpected(http::error_response(401, "not_signed_in", "sign in first: no session cookie"));
  std::lock_guard lock(services.db_mutex);
  auto session = auth::Accounts(services.db).session(token, now_s());
  if (!session) return std::unexpected(auth_error(session.error()));
  if (!*session) return std::unexpected(http::error_response(401, "not_signed_in", "the session has ended; sign in again"));
  if ((*session)->user.must_change_password && pending == PendingPassword::refused)
    return std::unexpected(
        http::error_response(403, "password_change_required", "choose a new password first: PUT /api/v1/session/password"));
  if ((*session)->room_only && room == RoomScope::refused)
    return std::unexpected(
        http::error_response(403, "room_session_only", "this session was opened by a room's invite link and may only follow the room"));
  for (auth::Role role : roles)
    if ((*session)->user.role == role) return std::move(**session);
  return std::unexpected(
      http::error_response(403, "forbidden", fmt::format("{}s may not do this", auth::to_string((*session)->user.role))));
}

std::expected<auth::Session, ApiResponse> authorize_any(const AuthServices& services, const ApiRequest& request, RoomScope room) {
  return authorize(services, request, {auth::Role::admin, auth::Role::teacher, auth::Role::rater, auth::Role::child},
                   PendingPassword::refused, room);
}

std::expected<auth::Session, ApiResponse> authorize_staff(const AuthServices& services, const ApiRequest& request) {
  return authorize(services, request, {auth::Role::admin, auth::Role::teacher});
}

std::expected<auth::Session, ApiResponse> authorize_rater(const AuthServices& services, const ApiRequest& request) {
  return authorize(services, request, {auth::Role::admin, auth::Role::teacher, auth::Role::rater});
}

std::expected<auth::Session, ApiResponse> authorize_child(const AuthServices& services, const ApiRequest& request) {
  return authorize(services, request, {auth::Role::child});
}

void append_failure_reports(store::Database& db, auth::FailureLimiter& failures, std::int64_t now_s, bool all) {
  for (const auth::FailureReport& r : failures.take_reports(now_s, all)) {
    auto appended = auth::AuditLog(db).append({.actor_user_id = 0,
                                               .action = "login_failed",
                                               .object_kind = auth::failure_kind_name(r.kind),
                                               .address = r.address,
                                               .count = r.count},
                                              r.first_s);
    if (!appended)
      spdlog::error("event=audit_failed action=login_failed object_kind={} count={} error=\"{}\"", auth::failure_kind_name(r.kind), r.count,
                    appended.error().message);
  }
}

void add_auth_routes(http::Router& router, AuthServices services) {
  using H = AuthHandlers;
  auto h = std::make_shared<H>(services);
  router.add("POST", "/api/v1/session", "Sign in with name and password", bind_member(h, &H::login));
  router.add("GET", "/api/v1/session", "The signed-in user and session", bind_member(h, &H::current));
  router.add("DELETE", "/api/v1/session", "Sign out", bind_member(h, &H::logout));
  router.add("POST", "/api/v1/session/child", "A child's device signs in with a code", bind_member(h, &H::child_login));
  router.add("PUT", "/api/v1/session/password", "Change the signed-in user's password", bind_member(h, &H::change_password));
  router.add("GET", "/api/v1/users", "List users (admin)", bind_member(h, &H::list_users));
  router.add("POST", "/api/v1/users", "Add a staff user with a one-time password (admin)", bind_member(h, &H::add_user));
  router.add("PATCH", "/api/v1/users/{id}", "Disable or enable a user (admin)", bind_member(h, &H::update_user));
  router.add("GET", "/api/v1/audit", "The audit log, newest first (admin)", bind_member(h, &H::audit_log));
}

}  // namespace fayin::api
