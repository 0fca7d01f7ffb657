#include "store/migrations.hpp"

#include <charconv>

namespace fayin::store {
namespace {

// "001_speakers.sql" -> 1; -1 when the name does not start with a number and '_'.
int migration_number(std::string_view name) {
  int number = -1;
  const auto [ptr, ec] = std::from_chars(name.data(), name.data() + name.size(), number);
  if (ec != std::errc() || ptr == name.data() + name.size() || *ptr != '_') return -1;
  return number;
}

}  // namespace

std::expected<int, StoreError> schema_version(Database& db) {
  if (auto ok = db.exec("CREATE TABLE IF NOT EXISTS schema_migrations ("
                        " version INTEGER PRIMARY KEY, name TEXT NOT NULL,"
                        " applied_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))) STRICT");
      !ok)
    return std::unexpected(ok.error());
  auto stmt = db.prepare("SELECT coalesce(max(version), 0) FROM schema_migrations");
  if (!stmt) return std::unexpected(stmt.error());
  auto row = stmt->step();
  if (!row) return std::unexpected(row.error());
  return static_cast<int>(stmt->integer(0));
}

std::expected<int, StoreError> migrate(Database& db, std::span<const EmbeddedFile> migrations) {
  auto current = schema_version(db);
  if (!current) return std::unexpected(current.error());
  int newest = 0;
  int applied = 0;
  for (const EmbeddedFile& file : migrations) {
    const int number = migration_number(file.name);
    if (number <= newest) return std::unexpected(StoreError{"store: migration " + std::string(file.name) + " is out of order"});
    newest = number;
    if (number <= *current) continue;
    bool ran = false;
    auto ok = db.transaction([&]() -> std::expected<void, StoreError> {
      // Another process may have applied it between our read and our write lock: read again under the lock.
      auto locked = schema_version(db);
      if (!locked) return std::unexpected(locked.error());
      if (number <= *locked) return {};
      if (auto done = db.exec(file.bytes); !done) return done;
      ran = true;
      auto record = db.prepare("INSERT INTO schema_migrations (version, name) VALUES (?1, ?2)");
      if (!record) return std::unexpected(record.error());
      return record->bind(1, number).bind(2, file.name).run();
    });
    if (!ok) return std::unexpected(StoreError{ok.error().message + " (migration " + std::string(file.name) + ")"});
    applied += ran ? 1 : 0;
  }
  if (*current > newest)
    return std::unexpected(StoreError{"store: " + db.name() + ": schema version " + std::to_string(*current) +
                                      " is newer than this fayin knows (" + std::to_string(newest) + ")"});
  return applied;
}

}  // namespace fayin::store
