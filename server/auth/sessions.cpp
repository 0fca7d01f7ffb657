// Sessions (lookup, expiry, revocation) and child codes (issue, list, revoke). Sign-in is in login.cpp.
#include <algorithm>

#include "auth/accounts.hpp"
#include "auth/accounts_internal.hpp"
#include "auth/child_code.hpp"
#include "auth/token.hpp"

namespace fayin::auth {
namespace {

using detail::quote_name;
using detail::store_failure;

// Draws of a fresh code before giving up on finding one not in use (a collision needs ~1e6 live codes).
constexpr int kIssueAttempts = 4;

template <class Value>
std::expected<int, AuthError> delete_where(store::Database& db, std::string_view sql, const Value& value) {
  auto stmt = db.prepare(sql);
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  if (auto ok = stmt->bind(1, value).run(); !ok) return std::unexpected(store_failure(ok.error()));
  return static_cast<int>(db.changes());
}

}  // namespace

std::expected<std::optional<Session>, AuthError> Accounts::session(std::string_view token, std::int64_t now_s) {
  if (token.size() != kTokenLength) return std::optional<Session>();
  return session_by_hash(token_hash(token), now_s, true);
}

std::expected<std::optional<Session>, AuthError> Accounts::session_by_hash(std::string_view hash, std::int64_t now_s, bool touch) {
  auto stmt = db_.prepare("SELECT " + std::string(detail::kUserColumns) +
                          ", s.id, s.created_s, s.last_seen_s, s.idle_expires_s, s.absolute_expires_s, s.room_only"
                          " FROM sessions s JOIN users u ON u.id = s.user_id WHERE s.token_hash = ?1");
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  auto row = stmt->bind(1, hash).step();
  if (!row) return std::unexpected(store_failure(row.error()));
  if (!*row) return std::optional<Session>();
  auto user = detail::read_user(*stmt, 0);
  if (!user) return std::unexpected(user.error());
  constexpr int c = detail::kUserColumnCount;
  Session s{stmt->integer(c), std::move(*user), stmt->integer(c + 1), stmt->integer(c + 2), stmt->integer(c + 3), stmt->integer(c + 4)};
  s.room_only = stmt->integer(c + 5) != 0;
  stmt->reset();

  const bool expired = now_s >= s.idle_expires_s || now_s >= s.absolute_expires_s;
  if (expired || s.user.disabled) {
    if (auto gone = delete_where(db_, "DELETE FROM sessions WHERE id = ?1", s.id); !gone) return std::unexpected(gone.error());
    return std::optional<Session>();
  }
  // Every request reads the session; only one a minute writes it (a write per request would serialize them).
  if (touch && now_s - s.last_seen_s >= kTouchInterval_s) {
    const std::int64_t idle = s.user.role == Role::child ? kChildIdle_s : kStaffIdle_s;
    s.last_seen_s = now_s;
    s.idle_expires_s = std::min(now_s + idle, s.absolute_expires_s);
    auto update = db_.prepare("UPDATE sessions SET last_seen_s = ?1, idle_expires_s = ?2 WHERE id = ?3");
    if (!update) return std::unexpected(store_failure(update.error()));
    if (auto ok = update->bind(1, s.last_seen_s).bind(2, s.idle_expires_s).bind(3, s.id).run(); !ok)
      return std::unexpected(store_failure(ok.error()));
  }
  return std::optional<Session>(std::move(s));
}

std::expected<bool, AuthError> Accounts::revoke(std::string_view token) {
  auto stmt = db_.prepare("DELETE FROM sessions WHERE token_hash = ?1");
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  if (auto ok = stmt->bind(1, token_hash(token)).run(); !ok) return std::unexpected(store_failure(ok.error()));
  return db_.changes() > 0;
}

std::expected<int, AuthError> Accounts::revoke_all(std::int64_t user_id) {
  return delete_where(db_, "DELETE FROM sessions WHERE user_id = ?1", user_id);
}

std::expected<int, AuthError> Accounts::revoke_sessions(const std::vector<std::string>& token_hashes) {
  int revoked = 0;
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    for (const std::string& hash : token_hashes) {
      auto n = delete_where(db_, "DELETE FROM sessions WHERE token_hash = ?1", std::string_view(hash));
      if (!n) return std::unexpected(n.error());
      revoked += *n;
    }
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return revoked;
}

std::expected<int, AuthError> Accounts::purge_expired(std::int64_t now_s) {
  int purged = 0;
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    const std::pair<std::string_view, std::int64_t> steps[] = {
        {"DELETE FROM sessions WHERE idle_expires_s <= ?1 OR absolute_expires_s <= ?1", now_s},
        {"DELETE FROM child_codes WHERE expires_s <= ?1", now_s},
        {"DELETE FROM login_failures WHERE at_s <= ?1", now_s - kFailureWindow_s},
    };
    for (const auto& [sql, bound] : steps) {
      auto n = delete_where(db_, sql, bound);
      if (!n) return std::unexpected(n.error());
      purged += *n;
    }
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return purged;
}

std::expected<int, AuthError> Accounts::forget_hashed_secrets() {
  int forgotten = 0;
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    // Every row of both: "WHERE 1 = ?1" keeps delete_where's one bound value.
    for (std::string_view sql : {"DELETE FROM sessions WHERE 1 = ?1", "DELETE FROM child_codes WHERE 1 = ?1"}) {
      auto n = delete_where(db_, sql, std::int64_t{1});
      if (!n) return std::unexpected(n.error());
      forgotten += *n;
    }
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return forgotten;
}

std::expected<NewChildCode, AuthError> Accounts::issue_child_code(std::int64_t child_user_id, std::int64_t issued_by_user_id,
                                                                  std::int64_t now_s) {
  auto child = enabled_child_user(child_user_id);
  if (!child) return std::unexpected(child.error());
  if (issued_by_user_id != 0) {
    auto issuer = user(issued_by_user_id);
    if (!issuer) return std::unexpected(issuer.error());
    if (issuer->role == Role::child || issuer->disabled)
      return std::unexpected(AuthError{AuthError::Kind::bad_input, "user " + quote_name(issuer->name) + " cannot issue child codes"});
  }
  for (int attempt = 0; attempt < kIssueAttempts; ++attempt) {
    NewChildCode issued;
    issued.code = new_child_code();
    const std::string hash = token_hash(*normalize_child_code(issued.code));
    auto taken = db_.prepare("SELECT 1 FROM child_codes WHERE code_hash = ?1");
    if (!taken) return std::unexpected(store_failure(taken.error()));
    auto row = taken->bind(1, hash).step();
    if (!row) return std::unexpected(store_failure(row.error()));
    if (*row) continue;
    issued.info = ChildCode{0, child_user_id, issued_by_user_id, now_s, now_s + kChildCodeLifetime_s};
    auto insert = db_.prepare(
        "INSERT INTO child_codes (code_hash, child_user_id, issued_by_user_id, created_s, expires_s)"
        " VALUES (?1, ?2, ?3, ?4, ?5) RETURNING id");
    if (!insert) return std::unexpected(store_failure(insert.error()));
    insert->bind(1, hash).bind(2, child_user_id).bind(4, now_s).bind(5, issued.info.expires_s);
    if (issued_by_user_id != 0)
      insert->bind(3, issued_by_user_id);
    else
      insert->bind_null(3);
    auto inserted = insert->step();
    if (!inserted) return std::unexpected(store_failure(inserted.error()));
    issued.info.id = insert->integer(0);
    if (auto ok = insert->run(); !ok) return std::unexpected(store_failure(ok.error()));
    return issued;
  }
  return std::unexpected(AuthError{AuthError::Kind::failure, "child code: no unused code found"});
}

std::expected<int, AuthError> Accounts::revoke_child_codes(std::int64_t child_user_id) {
  auto child = child_user(child_user_id);
  if (!child) return std::unexpected(child.error());
  int codes = 0;
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    auto n = delete_where(db_, "DELETE FROM child_codes WHERE child_user_id = ?1", child_user_id);
    if (!n) return std::unexpected(n.error());
    codes = *n;
    // A device signed in with a revoked code must not stay signed in: all of the child's sessions end.
    auto sessions = delete_where(db_, "DELETE FROM sessions WHERE user_id = ?1", child_user_id);
    if (!sessions) return std::unexpected(sessions.error());
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return codes;
}

std::expected<std::vector<ChildCode>, AuthError> Accounts::list_child_codes(std::int64_t child_user_id) {
  auto stmt = db_.prepare(
      "SELECT id, child_user_id, coalesce(issued_by_user_id, 0), created_s, expires_s FROM child_codes"
      " WHERE child_user_id = ?1 ORDER BY id DESC");
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  stmt->bind(1, child_user_id);
  std::vector<ChildCode> codes;
  while (true) {
    auto row = stmt->step();
    if (!row) return std::unexpected(store_failure(row.error()));
    if (!*row) return codes;
    codes.push_back(ChildCode{stmt->integer(0), stmt->integer(1), stmt->integer(2), stmt->integer(3), stmt->integer(4)});
  }
}

std::expected<std::vector<SessionRecord>, AuthError> Accounts::list_sessions(std::int64_t user_id) {
  auto stmt = db_.prepare(
      "SELECT id, created_s, last_seen_s, idle_expires_s, absolute_expires_s, address, room_only FROM sessions"
      " WHERE user_id = ?1 ORDER BY id");
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  stmt->bind(1, user_id);
  std::vector<SessionRecord> sessions;
  while (true) {
    auto row = stmt->step();
    if (!row) return std::unexpected(store_failure(row.error()));
    if (!*row) return sessions;
    sessions.push_back(SessionRecord{stmt->integer(0), stmt->integer(1), stmt->integer(2), stmt->integer(3), stmt->integer(4),
                                     stmt->text(5), stmt->integer(6) != 0});
  }
}

}  // namespace fayin::auth
