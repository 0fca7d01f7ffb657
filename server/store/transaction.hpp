#pragma once
// A transaction whose body fails with a library's own error (records::RecordsError, auth::AuthError,
// perception::PerceptionError), for the stores built on Database: the refusal comes back as it is, a failure of
// the store as that library's error.
#include <expected>
#include <optional>
#include <type_traits>
#include <utility>

#include "store/database.hpp"

namespace fayin::store {

// Runs body (returning std::expected<void, E>) in BEGIN IMMEDIATE ... COMMIT, or as a savepoint inside a
// transaction already running (Database::transaction); rolls back when body or the store fails, so a refused call
// leaves nothing behind. body's error is returned as it is; a StoreError (the BEGIN, the COMMIT) as as_error(it).
template <typename AsError, typename Body>
std::invoke_result_t<Body&> in_transaction(Database& db, AsError&& as_error, Body&& body) {
  using Result = std::invoke_result_t<Body&>;
  static_assert(std::is_void_v<typename Result::value_type>, "in_transaction: body returns std::expected<void, E>");
  std::optional<typename Result::error_type> refused;
  auto done = db.transaction([&]() -> std::expected<void, StoreError> {
    Result result = body();
    if (result) return {};
    refused = std::move(result.error());
    return std::unexpected(StoreError{"refused"});
  });
  if (refused) return std::unexpected(std::move(*refused));
  if (!done) return std::unexpected(as_error(done.error()));
  return {};
}

}  // namespace fayin::store
