#include "auth/audit.hpp"

#include <algorithm>
#include <limits>

#include "auth/accounts_internal.hpp"
#include "store/database.hpp"

namespace fayin::auth {
namespace {

constexpr std::size_t kMaxWordLength = 32;

bool is_word(std::string_view s) {
  return !s.empty() && s.size() <= kMaxWordLength &&
         std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; });
}

std::expected<std::vector<AuditEntry>, AuthError> read_entries(store::Statement& stmt) {
  std::vector<AuditEntry> entries;
  while (true) {
    auto row = stmt.step();
    if (!row) return std::unexpected(detail::store_failure(row.error()));
    if (!*row) return entries;
    entries.push_back(AuditEntry{stmt.integer(0), stmt.integer(1), stmt.integer(2), stmt.text(3), stmt.text(4), stmt.integer(5),
                                 stmt.text(6), stmt.integer(7)});
  }
}

constexpr std::string_view kEntryColumns = "SELECT id, at_s, actor_user_id, action, object_kind, object_id, address, count FROM audit_log";

}  // namespace

std::expected<std::int64_t, AuthError> AuditLog::append(const AuditEvent& event, std::int64_t now_s) {
  for (const auto& [field, value] : {std::pair{"action", event.action}, std::pair{"object kind", event.object_kind}})
    if (!is_word(value))
      return std::unexpected(AuthError{AuthError::Kind::bad_input, std::string("audit: ") + field + " " + detail::quote_name(value) +
                                                                       ": use 1-32 characters a-z and '_'"});
  if (event.count < 1)
    return std::unexpected(AuthError{AuthError::Kind::bad_input, "audit: count " + std::to_string(event.count) + ": must be at least 1"});
  if (event.actor_user_id < 0)
    return std::unexpected(
        AuthError{AuthError::Kind::bad_input, "audit: actor " + std::to_string(event.actor_user_id) + ": must be 0 or a user id"});
  auto insert = db_.prepare(
      "INSERT INTO audit_log (at_s, actor_user_id, action, object_kind, object_id, address, count)"
      " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) RETURNING id");
  if (!insert) return std::unexpected(detail::store_failure(insert.error()));
  insert->bind(1, now_s).bind(2, event.actor_user_id).bind(3, event.action).bind(4, event.object_kind);
  insert->bind(5, event.object_id).bind(6, detail::clip_address(event.address)).bind(7, event.count);
  auto row = insert->step();
  if (!row) return std::unexpected(detail::store_failure(row.error()));
  const std::int64_t id = insert->integer(0);
  if (auto ok = insert->run(); !ok) return std::unexpected(detail::store_failure(ok.error()));
  return id;
}

std::expected<std::vector<AuditEntry>, AuthError> AuditLog::list(int limit, std::int64_t before_id, const AuditFilter& filter) {
  if (limit < 1 || limit > kMaxAuditPage)
    return std::unexpected(
        AuthError{AuthError::Kind::bad_input, "audit: limit " + std::to_string(limit) + ": must be 1-" + std::to_string(kMaxAuditPage)});
  auto stmt = db_.prepare(std::string(kEntryColumns) +
                          " WHERE id < ?1 AND (?3 < 0 OR actor_user_id = ?3) AND (?4 = '' OR action = ?4) AND at_s >= ?5 AND at_s < ?6"
                          " ORDER BY id DESC LIMIT ?2");
  if (!stmt) return std::unexpected(detail::store_failure(stmt.error()));
  constexpr std::int64_t kNoEnd = std::numeric_limits<std::int64_t>::max();
  stmt->bind(1, before_id > 0 ? before_id : kNoEnd)
      .bind(2, limit)
      .bind(3, filter.actor_user_id)
      .bind(4, filter.action)
      .bind(5, filter.from_s)
      .bind(6, filter.to_s > 0 ? filter.to_s : kNoEnd);
  return read_entries(*stmt);
}

std::expected<std::vector<AuditEntry>, AuthError> AuditLog::by_actor(std::int64_t actor_user_id) {
  auto stmt = db_.prepare(std::string(kEntryColumns) + " WHERE actor_user_id = ?1 ORDER BY id");
  if (!stmt) return std::unexpected(detail::store_failure(stmt.error()));
  stmt->bind(1, actor_user_id);
  return read_entries(*stmt);
}

}  // namespace fayin::auth
