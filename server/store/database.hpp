#pragma once
// A SQLite connection configured as DESIGN.md §5 asks (WAL, foreign keys, busy timeout, synchronous=FULL, and
// secure_delete, so that deleted therapy records leave zeroed pages, not readable ones)
// and a prepared statement with parameter binding. Errors travel as values.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace fayin::store {

struct StoreError {
  std::string message;     // "store: fayin.db: unable to open database file"
  bool not_found = false;  // the record asked for does not exist (bad input, not a failure)
};

// How long a connection waits for another writer before failing.
inline constexpr int kBusyTimeout_ms = 5000;
inline constexpr int kWalRetry_ms = 10;  // the WAL switch's retry period on a new store (Database::open)

class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind_null(int index);

  // Advances: true when a row is available, false when done; an error otherwise.
  std::expected<bool, StoreError> step();
  // Steps until done; for statements without results.
  std::expected<void, StoreError> run();
  void reset();

  std::string text(int column) const;
  double real(int column) const;
  std::int64_t integer(int column) const;
  bool is_null(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
};

class Database {
 public:
  // Opens (creating when absent) and configures the database. ":memory:" opens a private in-memory one.
  static std::expected<Database, StoreError> open(const std::filesystem::path& path);

  Database(Database&&) noexcept = default;
  Database& operator=(Database&&) noexcept = default;

  // Runs one or more statements without parameters (schema scripts, pragmas).
  std::expected<void, StoreError> exec(std::string_view sql);
  std::expected<Statement, StoreError> prepare(std::string_view sql);
  // Rows inserted, changed or deleted by the most recent statement that finished.
  std::int64_t changes() const;

  // Runs fn inside BEGIN IMMEDIATE ... COMMIT, rolling back when fn returns an error (or throws). Called inside
  // another transaction's fn, it is a savepoint of that one: its rollback undoes only its own part, and its
  // changes are kept only if the outer transaction commits (api/route_helpers.hpp audited() wraps a change and its
  // audit entry this way).
  template <typename Fn>
  std::expected<void, StoreError> transaction(Fn&& fn) {
    const bool outer = depth_ == 0;
    if (auto ok = exec(outer ? "BEGIN IMMEDIATE" : "SAVEPOINT nested"); !ok) return ok;
    std::expected<void, StoreError> result = [&]() -> std::expected<void, StoreError> {
      Depth inside(depth_);
      try {
        return fn();
      } catch (...) {
        (void)exec(outer ? "ROLLBACK" : "ROLLBACK TO nested; RELEASE nested");
        throw;
      }
    }();
    if (!result) {
      (void)exec(outer ? "ROLLBACK" : "ROLLBACK TO nested; RELEASE nested");
      return result;
    }
    if (auto ok = exec(outer ? "COMMIT" : "RELEASE nested"); !ok) {
      (void)exec(outer ? "ROLLBACK" : "ROLLBACK TO nested; RELEASE nested");
      return ok;
    }
    return {};
  }

  const std::string& name() const { return name_; }
  sqlite3* handle() const { return db_.get(); }

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  // How many transaction() calls are running on this connection, for as long as one is.
  struct Depth {
    explicit Depth(int& count) : count_(count) { ++count_; }
    ~Depth() { --count_; }
    Depth(const Depth&) = delete;
    Depth& operator=(const Depth&) = delete;
    int& count_;
  };
  Database(sqlite3* db, std::string name) : db_(db), name_(std::move(name)) {}
  StoreError error(std::string_view what) const;

  std::unique_ptr<sqlite3, Closer> db_;
  std::string name_;
  int depth_ = 0;
};

}  // namespace fayin::store
