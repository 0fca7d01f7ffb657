// Sign-in: passwords and child codes, their rate limits (auth/failure_limiter.hpp), and opening a session.
#include <algorithm>
#include <mutex>

#include "auth/accounts.hpp"
#include "auth/accounts_internal.hpp"
#include "auth/child_code.hpp"
#include "auth/password.hpp"
#include "auth/token.hpp"

namespace fayin::auth {
namespace {

using detail::quote_name;
using detail::store_failure;

constexpr std::string_view kWrongPassword = "login: wrong user name or password";
constexpr std::string_view kWrongChildCode = "child code: wrong, expired or revoked";

// A hash of a random password with the current parameters: a name without a password is verified against
// it, so that a sign-in costs the same argon2 time whether or not the name exists.
const std::string& dummy_hash() {
  static std::once_flag once;
  static std::string hash;
  std::call_once(once, [] {
    auto made = hash_password(random_password());
    if (made) hash = std::move(*made);
  });
  return hash;
}

// The name as a login_failures account: ASCII letters folded to lower case (a tablet's keyboard capitalizes
// the first letter), nullopt when no user can have it.
std::optional<std::string> account_name(std::string_view typed) {
  std::string name(typed);
  std::transform(name.begin(), name.end(), name.begin(),
                 [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; });
  if (!check_user_name(name)) return std::nullopt;
  return name;
}

AuthError rate_limited(std::string_view what, std::string_view from, std::int64_t retry_s) {
  return AuthError{
      AuthError::Kind::rate_limited,
      std::string(what) + ": too many failed sign-ins " + std::string(from) + "; try again in " + std::to_string(retry_s) + " s",
      static_cast<int>(std::min<std::int64_t>(retry_s, kFailureWindow_s))};
}

}  // namespace

std::expected<void, AuthError> Accounts::check_rate(std::string_view what, FailureKind kind, const std::optional<std::string>& account,
                                                    std::string_view client, std::int64_t now_s) {
  if (!failures_) return std::unexpected(AuthError{AuthError::Kind::failure, std::string(what) + ": no failure limiter"});
  const std::string address = detail::rate_address(client);
  const auto refuse = [&](std::string_view from, std::int64_t wait) {
    failures_->refused(kind, address, now_s);
    return std::unexpected(rate_limited(what, from, wait));
  };
  if (account)
    if (const std::int64_t wait = failures_->account_wait(*account, now_s); wait > 0)
      return refuse("for user " + quote_name(*account), wait);
  if (const std::int64_t wait = failures_->address_wait(address, now_s); wait > 0) return refuse("from this address", wait);
  if (kind != FailureKind::password)
    if (const std::int64_t wait = failures_->global_wait(now_s); wait > 0) return refuse("on this server", wait);
  return {};
}

std::expected<void, AuthError> Accounts::record_failure(FailureKind kind, const std::optional<std::string>& account,
                                                        std::string_view client, std::int64_t now_s) {
  if (!failures_) return std::unexpected(AuthError{AuthError::Kind::failure, "sign-in: no failure limiter"});
  failures_->record(kind, account, detail::rate_address(client), now_s);
  return {};
}

std::expected<int, AuthError> Accounts::save_failures(const FailureLimiter& failures, std::int64_t now_s) {
  const std::vector<StoredFailure> rows = failures.snapshot(now_s);
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    if (auto ok = db_.exec("DELETE FROM login_failures"); !ok) return std::unexpected(store_failure(ok.error()));
    auto insert = db_.prepare("INSERT INTO login_failures (kind, account, address, at_s) VALUES (?1, ?2, ?3, ?4)");
    if (!insert) return std::unexpected(store_failure(insert.error()));
    for (const StoredFailure& f : rows) {
      insert->reset();
      // kind only tells the global budget's rows (neither account nor address) from the others.
      insert->bind(1, std::string_view(f.account || !f.address.empty() ? "password" : "child_code"));
      if (f.account)
        insert->bind(2, std::string_view(*f.account));
      else
        insert->bind_null(2);
      if (auto ok = insert->bind(3, std::string_view(f.address)).bind(4, f.at_s).run(); !ok)
        return std::unexpected(store_failure(ok.error()));
    }
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return static_cast<int>(rows.size());
}

std::expected<int, AuthError> Accounts::load_failures(FailureLimiter& failures, std::int64_t now_s) {
  std::vector<StoredFailure> rows;
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    auto stmt = db_.prepare("SELECT account, address, at_s FROM login_failures WHERE at_s > ?1 ORDER BY at_s");
    if (!stmt) return std::unexpected(store_failure(stmt.error()));
    stmt->bind(1, now_s - kFailureWindow_s);
    while (true) {
      auto row = stmt->step();
      if (!row) return std::unexpected(store_failure(row.error()));
      if (!*row) break;
      const std::int64_t at_s = stmt->integer(2);
      std::string address = stmt->text(1);
      // A row written per failure before the limiter (both columns) counts for both, as it did then.
      if (!stmt->is_null(0)) rows.push_back(StoredFailure{stmt->text(0), "", at_s});
      if (!address.empty() || stmt->is_null(0)) rows.push_back(StoredFailure{std::nullopt, std::move(address), at_s});
    }
    if (auto ok = db_.exec("DELETE FROM login_failures"); !ok) return std::unexpected(store_failure(ok.error()));
    return {};
  });
  if (!done) return std::unexpected(done.error());
  failures.restore(rows, now_s);
  return static_cast<int>(rows.size());
}

std::expected<NewSession, AuthError> Accounts::open_session(const User& user, std::string_view address, std::int64_t now_s,
                                                            std::optional<std::int64_t> lifetime_s, bool room_only) {
  const bool child = user.role == Role::child;
  NewSession fresh;
  fresh.token = new_token();
  Session& s = fresh.session;
  s.user = user;
  s.created_s = s.last_seen_s = now_s;
  s.absolute_expires_s = now_s + lifetime_s.value_or(child ? kChildAbsolute_s : kStaffAbsolute_s);
  s.idle_expires_s = std::min(now_s + lifetime_s.value_or(child ? kChildIdle_s : kStaffIdle_s), s.absolute_expires_s);
  auto insert = db_.prepare(
      "INSERT INTO sessions (token_hash, user_id, created_s, last_seen_s, idle_expires_s, absolute_expires_s, address, room_only) "
      "VALUES (?1, ?2, ?3, ?3, ?4, ?5, ?6, ?7) RETURNING id");
  if (!insert) return std::unexpected(store_failure(insert.error()));
  insert->bind(1, token_hash(fresh.token)).bind(2, user.id).bind(3, now_s).bind(4, s.idle_expires_s);
  insert->bind(5, s.absolute_expires_s).bind(6, address).bind(7, std::int64_t{room_only ? 1 : 0});
  s.room_only = room_only;
  auto row = insert->step();
  if (!row) return std::unexpected(store_failure(row.error()));
  if (!*row) return std::unexpected(AuthError{AuthError::Kind::failure, "store: session insert returned no id"});
  s.id = insert->integer(0);
  if (auto ok = insert->run(); !ok) return std::unexpected(store_failure(ok.error()));
  return fresh;
}

std::expected<NewSession, AuthError> Accounts::login(std::string_view name, std::string_view password, std::string_view address,
                                                     std::int64_t now_s) {
  const std::string from = detail::clip_address(address);
  const std::optional<std::string> account = account_name(name);
  // The refusal comes before any argon2, so that an attacker over the limit costs the server nothing.
  if (auto ok = check_rate("login", FailureKind::password, account, from, now_s); !ok) return std::unexpected(ok.error());

  std::optional<User> found;
  std::string hash;
  if (account) {
    auto stmt = db_.prepare("SELECT " + std::string(detail::kUserColumns) + ", u.password_hash FROM users u WHERE u.name = ?1");
    if (!stmt) return std::unexpected(store_failure(stmt.error()));
    auto row = stmt->bind(1, std::string_view(*account)).step();
    if (!row) return std::unexpected(store_failure(row.error()));
    if (*row && !stmt->is_null(detail::kUserColumnCount)) {
      auto user = detail::read_user(*stmt, 0);
      if (!user) return std::unexpected(user.error());
      found = std::move(*user);
      hash = stmt->text(detail::kUserColumnCount);
    }
  }
  // Unknown names and children (no password) pay the same argon2 as a wrong password: names cannot be probed.
  const bool matches = password.size() <= kMaxPasswordBytes && verify_password(found ? hash : dummy_hash(), password);
  if (!found || !matches) {
    if (auto ok = record_failure(FailureKind::password, account, from, now_s); !ok) return std::unexpected(ok.error());
    return std::unexpected(AuthError{AuthError::Kind::bad_credentials, std::string(kWrongPassword)});
  }
  if (found->disabled)
    return std::unexpected(AuthError{AuthError::Kind::bad_credentials, "login: user " + quote_name(found->name) + " is disabled"});

  std::optional<std::string> rehashed;
  if (needs_rehash(hash)) {
    auto fresh = hash_password(password);
    if (fresh) rehashed = std::move(*fresh);  // a failed rehash keeps the old hash; the sign-in still succeeds
  }
  NewSession opened;
  failures_->clear_account(*account);
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    if (rehashed) {
      auto update = db_.prepare("UPDATE users SET password_hash = ?1 WHERE id = ?2");
      if (!update) return std::unexpected(store_failure(update.error()));
      if (auto ok = update->bind(1, std::string_view(*rehashed)).bind(2, found->id).run(); !ok)
        return std::unexpected(store_failure(ok.error()));
    }
    auto session = open_session(*found, from, now_s);
    if (!session) return std::unexpected(session.error());
    opened = std::move(*session);
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return opened;
}

std::expected<NewSession, AuthError> Accounts::redeem_child_code(std::string_view code, std::string_view address, std::int64_t now_s) {
  const std::string from = detail::clip_address(address);
  if (auto ok = check_rate("child code", FailureKind::child_code, std::nullopt, from, now_s); !ok) return std::unexpected(ok.error());
  const std::optional<std::string> normalized = normalize_child_code(code);
  std::optional<User> child;
  if (normalized) {
    auto stmt = db_.prepare("SELECT " + std::string(detail::kUserColumns) +
                            " FROM child_codes c JOIN users u ON u.id = c.child_user_id"
                            " WHERE c.code_hash = ?1 AND c.expires_s > ?2 AND u.disabled = 0 AND u.role = 'child'");
    if (!stmt) return std::unexpected(store_failure(stmt.error()));
    auto row = stmt->bind(1, token_hash(*normalized)).bind(2, now_s).step();
    if (!row) return std::unexpected(store_failure(row.error()));
    if (*row) {
      auto user = detail::read_user(*stmt, 0);
      if (!user) return std::unexpected(user.error());
      child = std::move(*user);
    }
  }
  if (!child) {
    if (auto ok = record_failure(FailureKind::child_code, std::nullopt, from, now_s); !ok) return std::unexpected(ok.error());
    return std::unexpected(AuthError{AuthError::Kind::bad_credentials, std::string(kWrongChildCode)});
  }
  return open_session(*child, from, now_s);
}

std::expected<void, AuthError> Accounts::check_invite_rate(std::string_view address, std::int64_t now_s) {
  // A failed join counts against the address and the global budget as a failed code does.
  return check_rate("room invite", FailureKind::room_invite, std::nullopt, detail::clip_address(address), now_s);
}

std::expected<void, AuthError> Accounts::record_invite_failure(std::string_view address, std::int64_t now_s) {
  return record_failure(FailureKind::room_invite, std::nullopt, detail::clip_address(address), now_s);
}

std::expected<NewSession, AuthError> Accounts::open_invited_session(std::int64_t child_user_id, std::string_view address,
                                                                    std::int64_t now_s) {
  auto child = enabled_child_user(child_user_id);
  if (!child) return std::unexpected(child.error());
  return open_session(*child, detail::clip_address(address), now_s, kInvitedSession_s, /*room_only=*/true);
}

}  // namespace fayin::auth
