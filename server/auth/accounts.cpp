// Accounts: users and their passwords. Sign-in is in login.cpp, sessions and child codes in sessions.cpp.
#include "auth/accounts.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cstring>

#include "auth/accounts_internal.hpp"
#include "auth/password.hpp"

namespace fayin::auth {
namespace detail {

AuthError store_failure(const store::StoreError& e) { return AuthError{AuthError::Kind::failure, e.message}; }

std::expected<User, AuthError> read_user(const store::Statement& row, int first) {
  User user;
  user.id = row.integer(first);
  user.name = row.text(first + 1);
  const std::string role = row.text(first + 2);
  const auto parsed = parse_role(role);
  if (!parsed)
    return std::unexpected(
        AuthError{AuthError::Kind::failure, "store: user " + std::to_string(user.id) + " has an unknown role '" + role + "'"});
  user.role = *parsed;
  user.disabled = row.integer(first + 3) != 0;
  user.created_s = row.integer(first + 4);
  user.must_change_password = row.integer(first + 5) != 0;
  return user;
}

std::string clip_address(std::string_view address) { return std::string(address.substr(0, std::min(address.size(), kMaxAddressLength))); }

std::string rate_address(std::string_view address) {
  const std::string text(address);
  in6_addr v6{};
  if (text.find(':') == std::string::npos || ::inet_pton(AF_INET6, text.c_str(), &v6) != 1) return text;
  if (IN6_IS_ADDR_V4MAPPED(&v6)) return text;
  std::memset(v6.s6_addr + 8, 0, 8);
  std::array<char, INET6_ADDRSTRLEN> prefix{};
  if (!::inet_ntop(AF_INET6, &v6, prefix.data(), prefix.size())) return text;
  return std::string(prefix.data()) + "/64";
}

std::string quote_name(std::string_view name) {
  if (name.size() <= kMaxNameLength) return "'" + std::string(name) + "'";
  return "'" + std::string(name.substr(0, kMaxNameLength)) + "...'";
}

}  // namespace detail

namespace {

using detail::quote_name;
using detail::store_failure;

AuthError bad_input(std::string message) { return AuthError{AuthError::Kind::bad_input, std::move(message)}; }

bool is_name_char(char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-'; }

std::expected<void, AuthError> check_staff_role(std::string_view name, Role role) {
  if (role != Role::child) return {};
  return std::unexpected(bad_input("user " + quote_name(name) + ": role child has no password (children sign in with a code)"));
}

// The user the query (with its one parameter bound by bind) finds, or nullopt.
template <typename Bind>
std::expected<std::optional<User>, AuthError> query_user(store::Database& db, std::string_view where, Bind&& bind) {
  auto stmt = db.prepare("SELECT " + std::string(detail::kUserColumns) + " FROM users u WHERE " + std::string(where));
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  bind(*stmt);
  auto row = stmt->step();
  if (!row) return std::unexpected(store_failure(row.error()));
  if (!*row) return std::optional<User>();
  auto user = detail::read_user(*stmt, 0);
  if (!user) return std::unexpected(user.error());
  return std::optional<User>(std::move(*user));
}

}  // namespace

std::expected<void, AuthError> check_user_name(std::string_view name) {
  const bool valid = !name.empty() && name.size() <= kMaxNameLength && std::all_of(name.begin(), name.end(), is_name_char);
  if (valid) return {};
  return std::unexpected(bad_input("user name " + quote_name(name) + ": use 1-" + std::to_string(kMaxNameLength) +
                                   " lower-case letters a-z, digits, '.', '_' or '-'"));
}

std::expected<User, AuthError> Accounts::insert_user(std::string_view name, Role role, const std::string* password_hash,
                                                     bool must_change_password, std::int64_t now_s) {
  User user;
  auto done = store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    auto existing = query_user(db_, "u.name = ?1", [&](store::Statement& s) { s.bind(1, name); });
    if (!existing) return std::unexpected(existing.error());
    if (*existing) return std::unexpected(AuthError{AuthError::Kind::conflict, "user " + quote_name(name) + " already exists"});
    auto insert = db_.prepare(
        // users has no AUTOINCREMENT: the id lies above every user id the audit log names, so that an erased
        // child's (or deleted user's) id is never given again and its entries never seem to be the new user's.
        "INSERT INTO users (id, name, role, password_hash, must_change_password, created_s) VALUES ("
        " (SELECT max(coalesce((SELECT max(id) FROM users), 0),"
        "   coalesce((SELECT max(object_id) FROM audit_log WHERE object_kind IN ('user', 'child')), 0),"
        "   coalesce((SELECT max(actor_user_id) FROM audit_log), 0)) + 1),"
        " ?1, ?2, ?3, ?4, ?5) RETURNING id");
    if (!insert) return std::unexpected(store_failure(insert.error()));
    insert->bind(1, name).bind(2, to_string(role)).bind(4, must_change_password ? 1 : 0).bind(5, now_s);
    if (password_hash)
      insert->bind(3, std::string_view(*password_hash));
    else
      insert->bind_null(3);
    auto row = insert->step();
    if (!row) return std::unexpected(store_failure(row.error()));
    user = User{insert->integer(0), std::string(name), role, false, now_s, must_change_password};
    return detail::as_auth(insert->run());
  });
  if (!done) return std::unexpected(done.error());
  return user;
}

std::expected<User, AuthError> Accounts::add_user(std::string_view name, Role role, std::string_view password, std::int64_t now_s) {
  if (auto ok = check_user_name(name); !ok) return std::unexpected(ok.error());
  if (auto ok = check_staff_role(name, role); !ok) return std::unexpected(ok.error());
  if (auto ok = check_password(password); !ok) return std::unexpected(ok.error());
  auto hash = hash_password(password);
  if (!hash) return std::unexpected(hash.error());
  return insert_user(name, role, &*hash, false, now_s);
}

std::expected<std::pair<User, std::string>, AuthError> Accounts::add_user_with_one_time_password(std::string_view name, Role role,
                                                                                                 std::int64_t now_s) {
  if (auto ok = check_user_name(name); !ok) return std::unexpected(ok.error());
  if (auto ok = check_staff_role(name, role); !ok) return std::unexpected(ok.error());
  std::string password = random_password();
  auto hash = hash_password(password);
  if (!hash) return std::unexpected(hash.error());
  auto user = insert_user(name, role, &*hash, true, now_s);
  if (!user) return std::unexpected(user.error());
  return std::pair{std::move(*user), std::move(password)};
}

std::expected<User, AuthError> Accounts::add_child_user(std::string_view name, std::int64_t now_s) {
  if (auto ok = check_user_name(name); !ok) return std::unexpected(ok.error());
  return insert_user(name, Role::child, nullptr, false, now_s);
}

std::expected<std::optional<std::pair<User, std::string>>, AuthError> Accounts::create_first_admin(std::int64_t now_s) {
  using Created = std::optional<std::pair<User, std::string>>;
  auto admin = query_user(db_, "u.role = 'admin' LIMIT 1", [](store::Statement&) {});
  if (!admin) return std::unexpected(admin.error());
  if (*admin) return Created();
  auto created = add_user_with_one_time_password(kFirstAdminName, Role::admin, now_s);
  if (created) return Created(std::move(*created));
  // Another process may have created it since the check above: that is the idempotent outcome, not an error.
  if (created.error().kind == AuthError::Kind::conflict) {
    auto again = query_user(db_, "u.role = 'admin' LIMIT 1", [](store::Statement&) {});
    if (again && *again) return Created();
    return std::unexpected(
        AuthError{AuthError::Kind::conflict, "first admin: user " + quote_name(kFirstAdminName) + " exists and is not an admin"});
  }
  return std::unexpected(created.error());
}

std::expected<User, AuthError> Accounts::find_user(std::string_view name) {
  if (auto ok = check_user_name(name); !ok) return std::unexpected(ok.error());
  auto found = query_user(db_, "u.name = ?1", [&](store::Statement& s) { s.bind(1, name); });
  if (!found) return std::unexpected(found.error());
  if (!*found) return std::unexpected(AuthError{AuthError::Kind::not_found, "user " + quote_name(name) + " not found"});
  return std::move(**found);
}

std::expected<User, AuthError> Accounts::user(std::int64_t user_id) {
  auto found = query_user(db_, "u.id = ?1", [&](store::Statement& s) { s.bind(1, user_id); });
  if (!found) return std::unexpected(found.error());
  if (!*found) return std::unexpected(AuthError{AuthError::Kind::not_found, "user id " + std::to_string(user_id) + " not found"});
  return std::move(**found);
}

std::expected<User, AuthError> Accounts::child_user(std::int64_t child_user_id) {
  auto child = user(child_user_id);
  if (!child) return std::unexpected(child.error());
  if (child->role != Role::child)
    return std::unexpected(AuthError{AuthError::Kind::bad_input, "user " + quote_name(child->name) + " is not a child"});
  return child;
}

std::expected<User, AuthError> Accounts::enabled_child_user(std::int64_t child_user_id) {
  auto child = child_user(child_user_id);
  if (!child) return std::unexpected(child.error());
  if (child->disabled) return std::unexpected(AuthError{AuthError::Kind::bad_input, "user " + quote_name(child->name) + " is disabled"});
  return child;
}

std::expected<std::vector<User>, AuthError> Accounts::list_users() {
  auto stmt = db_.prepare("SELECT " + std::string(detail::kUserColumns) + " FROM users u ORDER BY u.id");
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  std::vector<User> users;
  while (true) {
    auto row = stmt->step();
    if (!row) return std::unexpected(store_failure(row.error()));
    if (!*row) return users;
    auto user = detail::read_user(*stmt, 0);
    if (!user) return std::unexpected(user.error());
    users.push_back(std::move(*user));
  }
}

std::expected<void, AuthError> Accounts::set_password(std::int64_t user_id, std::string_view new_password, std::int64_t keep_session_id) {
  auto target = user(user_id);
  if (!target) return std::unexpected(target.error());
  if (auto ok = check_staff_role(target->name, target->role); !ok) return std::unexpected(ok.error());
  if (auto ok = check_password(new_password); !ok) return std::unexpected(ok.error());
  auto hash = hash_password(new_password);
  if (!hash) return std::unexpected(hash.error());
  return store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    auto update = db_.prepare("UPDATE users SET password_hash = ?1, must_change_password = 0 WHERE id = ?2");
    if (!update) return std::unexpected(store_failure(update.error()));
    if (auto ok = update->bind(1, std::string_view(*hash)).bind(2, user_id).run(); !ok) return std::unexpected(store_failure(ok.error()));
    // Whoever knew the old password may hold a session: every other one ends with it.
    auto revoke = db_.prepare("DELETE FROM sessions WHERE user_id = ?1 AND id != ?2");
    if (!revoke) return std::unexpected(store_failure(revoke.error()));
    return detail::as_auth(revoke->bind(1, user_id).bind(2, keep_session_id).run());
  });
}

std::expected<void, AuthError> Accounts::set_disabled(std::int64_t user_id, bool disabled) {
  auto target = user(user_id);
  if (!target) return std::unexpected(target.error());
  return store::in_transaction(db_, store_failure, [&]() -> std::expected<void, AuthError> {
    if (disabled && target->role == Role::admin && !target->disabled) {
      auto others = db_.prepare("SELECT count(*) FROM users WHERE role = 'admin' AND disabled = 0 AND id != ?1");
      if (!others) return std::unexpected(store_failure(others.error()));
      auto row = others->bind(1, user_id).step();
      if (!row) return std::unexpected(store_failure(row.error()));
      if (others->integer(0) == 0)
        return std::unexpected(AuthError{AuthError::Kind::conflict, "user " + quote_name(target->name) + " is the last enabled admin"});
    }
    auto update = db_.prepare("UPDATE users SET disabled = ?1 WHERE id = ?2");
    if (!update) return std::unexpected(store_failure(update.error()));
    if (auto ok = update->bind(1, disabled ? 1 : 0).bind(2, user_id).run(); !ok) return std::unexpected(store_failure(ok.error()));
    if (!disabled) return {};
    auto revoke = db_.prepare("DELETE FROM sessions WHERE user_id = ?1");
    if (!revoke) return std::unexpected(store_failure(revoke.error()));
    return detail::as_auth(revoke->bind(1, user_id).run());
  });
}

}  // namespace fayin::auth
