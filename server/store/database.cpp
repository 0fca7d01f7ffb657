#include "store/database.hpp"

#include <sqlite3.h>

#include <chrono>
#include <thread>

namespace fayin::store {

Statement::Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) { other.stmt_ = nullptr; }

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::string_view text) {
  sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  return *this;
}

Statement& Statement::bind(int index, double value) {
  sqlite3_bind_double(stmt_, index, value);
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  sqlite3_bind_int64(stmt_, index, value);
  return *this;
}

Statement& Statement::bind_null(int index) {
  sqlite3_bind_null(stmt_, index);
  return *this;
}

std::expected<bool, StoreError> Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return std::unexpected(StoreError{std::string("store: ") + sqlite3_errmsg(db_)});
}

std::expected<void, StoreError> Statement::run() {
  while (true) {
    auto row = step();
    if (!row) return std::unexpected(row.error());
    if (!*row) return {};
  }
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::string Statement::text(int column) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
}

double Statement::real(int column) const { return sqlite3_column_double(stmt_, column); }

std::int64_t Statement::integer(int column) const { return sqlite3_column_int64(stmt_, column); }

bool Statement::is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

void Database::Closer::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

StoreError Database::error(std::string_view what) const {
  return StoreError{"store: " + name_ + ": " + std::string(what) + ": " + sqlite3_errmsg(db_.get())};
}

std::expected<Database, StoreError> Database::open(const std::filesystem::path& path) {
  sqlite3* raw = nullptr;
  const std::string name = path.string();
  const int rc = sqlite3_open_v2(name.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  Database db(raw, name);
  if (rc != SQLITE_OK) return std::unexpected(db.error("cannot open"));
  sqlite3_busy_timeout(raw, kBusyTimeout_ms);
  sqlite3_extended_result_codes(raw, 1);
  // Therapy records must survive a power cut: WAL with synchronous=FULL, and referential integrity.
  // Switching a new file to WAL takes an exclusive lock, and SQLite answers SQLITE_BUSY at once, without the busy
  // handler, to a connection that would deadlock waiting for it (two processes opening a new store together: 1 run
  // in about 100 of StoreTest.ConcurrentFirstOpensMigrateOnce under load failed so, "database is locked"). So the
  // switch is retried every kWalRetry_ms until the busy timeout.
  for (int waited_ms = 0;; waited_ms += kWalRetry_ms) {
    if (sqlite3_exec(raw, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr) == SQLITE_OK) break;
    if ((sqlite3_errcode(raw) & 0xff) != SQLITE_BUSY || waited_ms >= kBusyTimeout_ms) return std::unexpected(db.error("journal_mode=WAL"));
    std::this_thread::sleep_for(std::chrono::milliseconds(kWalRetry_ms));
  }
  if (auto ok = db.exec("PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON; PRAGMA secure_delete=ON;"); !ok)
    return std::unexpected(ok.error());
  return db;
}

std::expected<void, StoreError> Database::exec(std::string_view sql) {
  const std::string copy(sql);
  char* message = nullptr;
  if (sqlite3_exec(db_.get(), copy.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    StoreError e{"store: " + name_ + ": " + (message ? message : "error")};
    sqlite3_free(message);
    return std::unexpected(e);
  }
  return {};
}

std::int64_t Database::changes() const { return sqlite3_changes64(db_.get()); }

std::expected<Statement, StoreError> Database::prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_.get(), sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) != SQLITE_OK)
    return std::unexpected(error("prepare"));
  return Statement(db_.get(), stmt);
}

}  // namespace fayin::store
