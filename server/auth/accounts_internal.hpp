#pragma once
// What accounts.cpp, login.cpp and sessions.cpp share: store errors as AuthError, reading a user row, and
// a transaction whose body fails with an AuthError. Internal to fayin_auth.
#include <optional>

#include "auth/accounts.hpp"
#include "store/database.hpp"

namespace fayin::auth::detail {

// The columns read_user() expects, of users aliased u.
inline constexpr std::string_view kUserColumns = "u.id, u.name, u.role, u.disabled, u.created_s, u.must_change_password";
inline constexpr int kUserColumnCount = 6;

AuthError store_failure(const store::StoreError& e);

// done with its store error as a failure (g++ 12's std::expected has no transform_error yet).
inline std::expected<void, AuthError> as_auth(const std::expected<void, store::StoreError>& done) {
  if (done) return {};
  return std::unexpected(store_failure(done.error()));
}

// The user in columns first .. first + kUserColumnCount - 1 of row (as kUserColumns lists them).
std::expected<User, AuthError> read_user(const store::Statement& row, int first);

// address cut to kMaxAddressLength bytes.
std::string clip_address(std::string_view address);

// name as it appears in a message: quote_name, cut after kMaxNameLength bytes.
std::string quote_name(std::string_view name);

// Runs body in BEGIN IMMEDIATE ... COMMIT; rolls back when body (or the store) fails.
template <typename Body>
std::expected<void, AuthError> in_transaction(store::Database& db, Body&& body) {
  std::optional<AuthError> refused;
  auto done = db.transaction([&]() -> std::expected<void, store::StoreError> {
    std::expected<void, AuthError> result = body();
    if (result) return {};
    refused = std::move(result.error());
    return std::unexpected(store::StoreError{"refused"});
  });
  if (refused) return std::unexpected(std::move(*refused));
  if (!done) return std::unexpected(store_failure(done.error()));
  return {};
}

}  // namespace fayin::auth::detail
