#pragma once
// Forward-only schema migrations (schema/NNN_name.sql, compiled into the binary), applied at start in one
// transaction each and recorded in schema_migrations.
#include <expected>
#include <span>

#include "embedded.hpp"
#include "store/database.hpp"

namespace fayin::store {

// Applies every migration newer than the database's version, in order. Returns how many were applied.
// A database whose version is newer than the newest migration is refused (it was written by a newer fayin).
std::expected<int, StoreError> migrate(Database& db, std::span<const EmbeddedFile> migrations);

// The highest applied migration number, 0 for a new database.
std::expected<int, StoreError> schema_version(Database& db);

}  // namespace fayin::store
