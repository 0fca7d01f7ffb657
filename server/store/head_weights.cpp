#include "store/head_weights.hpp"

#include <sqlite3.h>

#include <memory>

namespace fayin::store {
namespace {

// store::Statement binds and reads text and numbers only; the weights are a BLOB (a STRICT BLOB column refuses
// TEXT), so these two statements use SQLite directly.
struct Finalizer {
  void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
};
using RawStatement = std::unique_ptr<sqlite3_stmt, Finalizer>;

StoreError sql_error(Database& db) { return StoreError{"store: " + db.name() + ": head_weights: " + sqlite3_errmsg(db.handle())}; }

std::expected<RawStatement, StoreError> prepare_raw(Database& db, std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) != SQLITE_OK)
    return std::unexpected(sql_error(db));
  return RawStatement(stmt);
}

}  // namespace

std::expected<std::optional<HeadWeights>, StoreError> load_head_weights(Database& db, std::string_view key) {
  auto stmt = prepare_raw(db, "SELECT part, rows, cols, sibson, barycentric, nearest, weights FROM head_weights WHERE key = ?1");
  if (!stmt) return std::unexpected(stmt.error());
  sqlite3_stmt* s = stmt->get();
  sqlite3_bind_text(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) return std::unexpected(sql_error(db));
  HeadWeights row;
  const auto* part = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  if (part) row.part.assign(part, static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
  row.rows = sqlite3_column_int64(s, 1);
  row.cols = sqlite3_column_int64(s, 2);
  row.sibson = sqlite3_column_int64(s, 3);
  row.barycentric = sqlite3_column_int64(s, 4);
  row.nearest = sqlite3_column_int64(s, 5);
  const auto* blob = static_cast<const unsigned char*>(sqlite3_column_blob(s, 6));
  if (blob) row.weights.assign(blob, blob + sqlite3_column_bytes(s, 6));
  return row;
}

std::expected<void, StoreError> save_head_weights(Database& db, std::string_view key, const HeadWeights& row) {
  return db.transaction([&]() -> std::expected<void, StoreError> {
    auto stmt = prepare_raw(db,
                            "INSERT OR REPLACE INTO head_weights (key, part, rows, cols, sibson, barycentric, nearest, weights) "
                            "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    if (!stmt) return std::unexpected(stmt.error());
    sqlite3_stmt* s = stmt->get();
    sqlite3_bind_text(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, row.part.data(), static_cast<int>(row.part.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(s, 3, row.rows);
    sqlite3_bind_int64(s, 4, row.cols);
    sqlite3_bind_int64(s, 5, row.sibson);
    sqlite3_bind_int64(s, 6, row.barycentric);
    sqlite3_bind_int64(s, 7, row.nearest);
    // A zero-length blob bound from a null pointer would be NULL, which the column refuses: bind "" instead.
    static constexpr unsigned char kEmpty = 0;
    sqlite3_bind_blob64(s, 8, row.weights.empty() ? &kEmpty : row.weights.data(), row.weights.size(), SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_DONE) return std::unexpected(sql_error(db));
    return {};
  });
}

}  // namespace fayin::store
