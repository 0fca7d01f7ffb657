#pragma once
// What accounts.cpp, login.cpp and sessions.cpp share: store errors as AuthError (a transaction's too, with
// store::in_transaction) and reading a user row. Internal to fayin_auth.
#include "auth/accounts.hpp"
#include "store/database.hpp"
#include "store/transaction.hpp"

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

// The key an address's failures are counted under: an IPv6 address by its /64 ("2001:db8:1:2::/64"), since one
// subscriber usually holds a whole /64 and could otherwise take a fresh address per guess; anything else as it is.
std::string rate_address(std::string_view address);

// name as it appears in a message: quote_name, cut after kMaxNameLength bytes.
std::string quote_name(std::string_view name);

}  // namespace fayin::auth::detail
