#pragma once
// What the route files share: the clock, private answers, a handler class's members bound as routes behind the
// session check, the lock around what a route reaches, whole-text integers, a body of string fields and the audit
// entry each change or read appends. No Beast.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <expected>
#include <functional>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "api/auth_routes.hpp"
#include "api/json_response.hpp"
#include "auth/accounts.hpp"
#include "auth/audit.hpp"
#include "auth/auth_error.hpp"
#include "http/api.hpp"
#include "http/json_body.hpp"
#include "http/router.hpp"
#include "store/database.hpp"

namespace fayin::api {

// The request, its answer and the callback that sends it, as every route file names them.
using http::ApiRequest;
using http::ApiResponse;
using http::Respond;

inline std::int64_t now_s() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Answers about sessions, users and children are never cached, by the browser or anything between.
inline http::ApiResponse private_json(int status, const nlohmann::json& body) {
  http::ApiResponse r = json_response(status, body);
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

// 201 Created: the made object's JSON, private as private_json(), and where it now is ("/api/v1/drills/7").
inline http::ApiResponse created(std::string location, const nlohmann::json& body) {
  http::ApiResponse r = private_json(201, body);
  r.headers.emplace_back("Location", std::move(location));
  return r;
}

// respond, with Cache-Control: no-store added to every answer that does not set its own (errors included): for
// route groups whose answers all name people (children, raters, rooms).
inline http::Respond no_store(http::Respond respond) {
  return [respond = std::move(respond)](http::ApiResponse answer) {
    const bool has = std::any_of(answer.headers.begin(), answer.headers.end(), [](const auto& kv) { return kv.first == "Cache-Control"; });
    if (!has) answer.headers.emplace_back("Cache-Control", "no-store");
    respond(std::move(answer));
  };
}

// handler with every answer it gives, errors included, kept out of caches (no_store).
template <typename Handler>
auto private_answers(Handler handler) {
  return [handler = std::move(handler)](const http::ApiRequest& req, http::Respond respond) { handler(req, no_store(std::move(respond))); };
}

// The member fn of a route group's handler class as a callable that keeps handlers alive: (*handlers.*fn)(args...).
// A member taking (request, respond) is a route handler as it is; others go through a wrapper (session_route()).
template <typename Handlers, typename Fn>
auto bind_member(std::shared_ptr<Handlers> handlers, Fn Handlers::*fn) {
  return [handlers = std::move(handlers), fn](auto&&... args) { return std::invoke(fn, *handlers, std::forward<decltype(args)>(args)...); };
}

// The route of answer(session, request) -> ApiResponse: it runs once who has found the request's session, else
// who's 401/403 is the answer.
template <typename Answer>
http::Handler session_route(const AuthServices& services, Authorizer who, Answer answer) {
  return [services, who, answer = std::move(answer)](const http::ApiRequest& request, http::Respond respond) {
    auto session = who(services, request);
    if (!session) return respond(std::move(session.error()));
    respond(answer(*session, request));
  };
}

// What adds routes to router: add(method, pattern, summary, member) adds the route handler make(member) makes of a
// handler class's member, so that a route group's table is one line a route.
template <typename Make>
auto route_adder(http::Router& router, Make make) {
  return [&router, make = std::move(make)](std::string method, std::string pattern, std::string summary, auto member) {
    router.add(std::move(method), std::move(pattern), std::move(summary), make(member));
  };
}

// What adds routes for whom who admits, the member answering (session, request) -> ApiResponse, every answer no-store
// (they name people): route_adder() of session_route().
template <typename Handlers>
auto private_session_routes(http::Router& router, const AuthServices& services, std::shared_ptr<Handlers> handlers, Authorizer who) {
  return route_adder(router, [services, handlers = std::move(handlers), who](auto member) {
    return private_answers(session_route(services, who, bind_member(handlers, member)));
  });
}

// A route group's one Handlers, made from services and shared by its routes, and per authorizer what adds its routes
// for whom that one admits (private_session_routes): `const auto [staff, own] = private_route_group<H>(router,
// services, authorize_staff, authorize_child);`.
template <typename Handlers, typename Services, typename... Authorizers>
auto private_route_group(http::Router& router, const Services& services, Authorizers... who) {
  auto handlers = std::make_shared<Handlers>(services);
  return std::tuple{private_session_routes(router, services.auth, handlers, who)...};
}

// handler (a route handler) behind authorize_any(): it runs once the request's session is found, else the 401/403 is
// the answer. room: whether a room's invite session may use it (docs/rooms.md: only what the room page needs).
template <typename Handler>
http::Handler signed_in(const AuthServices& services, Handler handler, RoomScope room = RoomScope::refused) {
  return [services, handler = std::move(handler), room](const http::ApiRequest& request, http::Respond respond) {
    if (auto session = authorize_any(services, request, room); !session) return respond(std::move(session.error()));
    handler(request, std::move(respond));
  };
}

// 204 No Content, for a change that has nothing to show.
inline http::ApiResponse no_content() {
  return http::ApiResponse{.status = 204, .content_type = "application/json", .body = "", .headers = {}};
}

// Under mutex: body(what find() found) when find (-> std::expected<T, ApiResponse>) finds it, else find's answer (a
// 404 for an id the caller may not reach), as what body returns: an ApiResponse or a std::expected<U, ApiResponse>.
template <typename Find, typename Body>
auto with_found(std::mutex& mutex, Find&& find, Body&& body) {
  std::lock_guard lock(mutex);
  auto found = find();
  using Answer = decltype(body(*found));
  if (!found) {
    if constexpr (std::is_same_v<Answer, http::ApiResponse>)
      return Answer(std::move(found.error()));
    else
      return Answer(std::unexpected(std::move(found.error())));
  }
  return Answer(body(*found));
}

// The whole of text as a decimal integer (std::from_chars: no spaces, no trailing characters).
template <typename T>
bool parse_integer(std::string_view text, T& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// The body as an object with string fields, exactly the required ones and none else.
inline std::expected<nlohmann::json, http::ApiResponse> string_fields(const http::ApiRequest& req,
                                                                      std::initializer_list<std::string_view> required,
                                                                      std::initializer_list<std::string_view> optional = {}) {
  auto body = http::parse_json_body(req);
  if (!body) return std::unexpected(body.error());
  if (!body->is_object()) return std::unexpected(http::error_response(422, "invalid_request", "body: a JSON object is required"));
  std::set<std::string_view> known(required);
  known.insert(optional.begin(), optional.end());
  for (const auto& [key, value] : body->items())
    if (!known.contains(key))
      return std::unexpected(http::error_response(422, "invalid_request", fmt::format("body: unknown field '{}'", key.substr(0, 64))));
  for (std::string_view key : required) {
    const auto it = body->find(key);
    if (it == body->end() || !it->is_string())
      return std::unexpected(http::error_response(422, "invalid_request", fmt::format("{}: a string is required", key)));
  }
  return std::move(*body);
}

// One place maps an accounts failure to HTTP (auth/auth_error.hpp).
inline http::ApiResponse auth_error(const auth::AuthError& e) {
  using Kind = auth::AuthError::Kind;
  switch (e.kind) {
    case Kind::bad_input: return http::error_response(422, "invalid_request", e.message);
    case Kind::not_found: return http::error_response(404, "not_found", e.message);
    case Kind::conflict: return http::error_response(409, "conflict", e.message);
    case Kind::bad_credentials: return http::error_response(401, "bad_credentials", e.message);
    case Kind::rate_limited: {
      http::ApiResponse r = http::error_response(429, "rate_limited", e.message);
      r.headers.emplace_back("Retry-After", std::to_string(e.retry_after_s));
      return r;
    }
    case Kind::failure: break;
  }
  return http::error_response(500, "store_failed", e.message);
}

// Appends one audit entry (ids only) in a transaction of its own; whether it was written. Called with the mutex
// of db held. For reads and events that change nothing the entry must name (a refused sign-in); a change is
// audited with audited(), in the change's transaction. An entry that cannot be written is logged, ids only;
// before showing a child's data, the caller refuses to show it (audit_refused()).
inline bool audit(store::Database& db, std::int64_t actor, std::string_view action, std::string_view kind, std::int64_t id,
                  std::string_view address) {
  auto appended = auth::AuditLog(db).append({actor, action, kind, id, address}, now_s());
  if (!appended)
    spdlog::error("event=audit_failed action={} object_kind={} object_id={} actor={} error=\"{}\"", action, kind, id, actor,
                  appended.error().message);
  return appended.has_value();
}

// Who does what to which kind of object, for audited().
struct AuditAs {
  std::int64_t actor = 0;
  std::string_view action;
  std::string_view kind;
  std::string_view address;
};

// The session's user doing action to an object of kind, from the request's address.
inline AuditAs audit_as(const auth::Session& session, const http::ApiRequest& req, std::string_view action, std::string_view kind) {
  return {session.user.id, action, kind, req.remote_address};
}

// The id of what a change made, as audited() takes it for an object the change creates.
inline constexpr auto id_of = [](const auto& made) { return made.id; };

// Runs change (a store call returning std::expected<T, E>) and appends its audit entry in one transaction, so a
// change is stored with its entry or not at all: with two commits, a kill between them kept records that had no
// entry (docs/reliability.md, "Crash safety"). object is the entry's object id, or for an object the change
// creates a callable that takes the change's value and returns its id. A refused change answers as_answer(its
// error) and leaves nothing; an entry or a commit that cannot be written undoes the change and answers 500.
// Called with the mutex of db held.
template <typename Object, typename Change, typename AsAnswer>
auto audited(store::Database& db, const AuditAs& as, Object object, Change&& change, AsAnswer&& as_answer)
    -> std::expected<typename std::invoke_result_t<Change&>::value_type, http::ApiResponse> {
  using Changed = std::invoke_result_t<Change&>;
  std::optional<Changed> changed;
  bool entry_failed = false;
  auto done = db.transaction([&]() -> std::expected<void, store::StoreError> {
    changed.emplace(change());
    if (!*changed) return std::unexpected(store::StoreError{"the change was refused"});
    std::int64_t id = 0;
    if constexpr (std::is_integral_v<Object>)
      id = object;
    else
      id = object(**changed);
    auto appended = auth::AuditLog(db).append({as.actor, as.action, as.kind, id, as.address}, now_s());
    if (appended) return {};
    entry_failed = true;
    return std::unexpected(store::StoreError{appended.error().message});
  });
  if (changed && !*changed) return std::unexpected(as_answer(changed->error()));
  if (!done) {
    spdlog::error("event={} action={} object_kind={} actor={} error=\"{}\"", entry_failed ? "audit_failed" : "store_failed", as.action,
                  as.kind, as.actor, done.error().message);
    return std::unexpected(entry_failed
                               ? http::error_response(500, "audit_failed", "the audit log could not be written, so the change was not made")
                               : http::error_response(500, "store_failed", done.error().message));
  }
  if constexpr (std::is_void_v<typename Changed::value_type>)
    return {};
  else
    return std::move(**changed);
}

// A read of a child's data whose audit entry could not be written is not answered (fail closed).
inline http::ApiResponse audit_refused() {
  return http::error_response(500, "audit_failed", "the audit log could not be written, so the data is not shown");
}

}  // namespace fayin::api
