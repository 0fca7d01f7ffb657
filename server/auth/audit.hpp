#pragma once
// The append-only audit log of DESIGN.md §5: who did what to which object, when and from where. Ids only,
// never content (no child's pseudonym, no text, no audio), so the log can be shown to admins and kept
// after a child is erased. The table's triggers refuse DELETE and every UPDATE but blanking an address, which
// erasing a child does to the entries it was the actor of (schema/004_accounts.sql, 009_audit_address_erasure.sql).
//
// Like Accounts, not thread-safe: the caller serializes calls on one Database with its own mutex.
#include <cstdint>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "auth/auth_error.hpp"

namespace fayin::store {
class Database;
}

namespace fayin::auth {

// A page of list() holds at most this many entries.
inline constexpr int kMaxAuditPage = 1000;

// action:      read, create, update, delete, export, login, logout, login_failed, ...
// object_kind: child, record, drill, user, session, child_code, ...
// Both are 1-32 characters of a-z and '_' (a vocabulary, not free text).
struct AuditEvent {
  std::int64_t actor_user_id = 0;  // 0: the system or the command line
  std::string_view action;
  std::string_view object_kind;
  std::int64_t object_id = 0;
  std::string_view address;  // the client's address; cut to kMaxAddressLength bytes
  std::int64_t count = 1;    // how many like events one entry stands for (failed sign-ins of a window: >= 1)
};

struct AuditEntry {
  std::int64_t id = 0;  // increasing in the order of appending
  std::int64_t at_s = 0;
  std::int64_t actor_user_id = 0;
  std::string action;
  std::string object_kind;
  std::int64_t object_id = 0;
  std::string address;
  std::int64_t count = 1;
};

// Which entries list() returns; every field's default lets every entry through.
struct AuditFilter {
  std::int64_t actor_user_id = -1;  // -1: anyone; 0: the system
  std::string action;               // "": any action
  std::int64_t from_s = 0;          // at_s >= from_s
  std::int64_t to_s = 0;            // at_s < to_s; 0: no end
};

class AuditLog {
 public:
  explicit AuditLog(store::Database& db) : db_(db) {}

  // Appends event at now_s; its id. bad_input for an action or object kind outside the vocabulary's syntax.
  std::expected<std::int64_t, AuthError> append(const AuditEvent& event, std::int64_t now_s);

  // Up to limit (1-kMaxAuditPage) entries with id < before_id (0: from the newest) that pass filter, newest
  // first; pass the last entry's id as before_id for the next page.
  std::expected<std::vector<AuditEntry>, AuthError> list(int limit, std::int64_t before_id = 0, const AuditFilter& filter = {});
  // Every entry whose actor is the user (a child's own sign-ins and plays, for its export), oldest first.
  std::expected<std::vector<AuditEntry>, AuthError> by_actor(std::int64_t actor_user_id);

 private:
  store::Database& db_;
};

}  // namespace fayin::auth
