#include "cli/store_file.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>
#include <memory>
#include <system_error>

#include "embedded.hpp"
#include "store/database.hpp"

namespace fayin::cli {
namespace {

// The tables whose row counts a backup and a restore report: what an operator checks a copy by.
constexpr const char* kMainTables[] = {"users", "children",         "error_records",      "record_audio", "drills",   "assignments",
                                       "plays", "perception_tests", "perception_answers", "recordings",   "audit_log"};

struct Closer {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using Connection = std::unique_ptr<sqlite3, Closer>;

// SQLite's verdict on a file that is not a database, or a damaged one, is the input's fault; anything else
// (a full disk, an I/O error, a lock) is the machine's.
CommandError sqlite_error(sqlite3* db, int rc, const std::string& what, int corrupt_exit) {
  const int primary = rc & 0xff;
  const int code = primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB ? corrupt_exit : kExitFailure;
  return CommandError{code, what + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc))};
}

std::expected<Connection, CommandError> open_existing(const std::filesystem::path& path, const std::string& label, int corrupt_exit) {
  sqlite3* raw = nullptr;
  // No SQLITE_OPEN_CREATE: a missing file is an error here, never a new empty store.
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr);
  Connection db(raw);
  if (rc != SQLITE_OK) return std::unexpected(sqlite_error(raw, rc, label + ": cannot open", corrupt_exit));
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, store::kBusyTimeout_ms);
  return db;
}

// The first column of every row of sql, as text.
std::expected<std::vector<std::string>, CommandError> column(sqlite3* db, const std::string& sql, const std::string& label,
                                                             int corrupt_exit) {
  sqlite3_stmt* raw = nullptr;
  int rc = sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &raw, nullptr);
  std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)> stmt(raw, &sqlite3_finalize);
  if (rc != SQLITE_OK) return std::unexpected(sqlite_error(db, rc, label, corrupt_exit));
  std::vector<std::string> values;
  while ((rc = sqlite3_step(raw)) == SQLITE_ROW) {
    const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(raw, 0));
    values.emplace_back(text ? text : "");
  }
  if (rc != SQLITE_DONE) return std::unexpected(sqlite_error(db, rc, label, corrupt_exit));
  return values;
}

std::expected<bool, CommandError> has_table(sqlite3* db, const std::string& table, const std::string& label, int corrupt_exit) {
  // The names come from this file (kMainTables, schema_migrations), never from input.
  auto found = column(db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name = '" + table + "'", label, corrupt_exit);
  if (!found) return std::unexpected(found.error());
  return !found->empty();
}

std::expected<int, CommandError> read_version(sqlite3* db, const std::string& label, int corrupt_exit) {
  auto present = has_table(db, "schema_migrations", label, corrupt_exit);
  if (!present) return std::unexpected(present.error());
  if (!*present) return std::unexpected(CommandError{kExitBadInput, label + ": not a fayin store (it has no schema_migrations table)"});
  auto version = column(db, "SELECT coalesce(max(version), 0) FROM schema_migrations", label, corrupt_exit);
  if (!version) return std::unexpected(version.error());
  return std::stoi(version->front());
}

}  // namespace

int newest_schema_version() {
  int newest = 0;
  for (const EmbeddedFile& file : schema_migrations()) {
    int number = 0;
    const auto [ptr, ec] = std::from_chars(file.name.data(), file.name.data() + file.name.size(), number);
    if (ec == std::errc() && number > newest) newest = number;
  }
  return newest;
}

std::expected<StoreFacts, CommandError> check_copy(const std::filesystem::path& path, const std::string& label, int corrupt_exit) {
  StoreFacts facts;
  {
    auto db = open_existing(path, label, corrupt_exit);
    if (!db) return std::unexpected(db.error());
    // A copy is one file: a copy taken of a live store in WAL mode has its WAL folded in and removed here.
    auto mode = column(db->get(), "PRAGMA journal_mode=DELETE", label + ": journal_mode", corrupt_exit);
    if (!mode) return std::unexpected(mode.error());
    auto check = column(db->get(), "PRAGMA integrity_check", label + ": integrity_check", corrupt_exit);
    if (!check) return std::unexpected(check.error());
    if (check->size() != 1 || check->front() != "ok") {
      // SQLite answers a row per problem, or one row of lines headed "*** in database main ***": one line here.
      std::vector<std::string> problems;
      for (const std::string& row : *check)
        for (std::size_t at = 0; at <= row.size();) {
          const std::size_t end = std::min(row.find('\n', at), row.size());
          if (const std::string line = row.substr(at, end - at); !line.empty() && !line.starts_with("***")) problems.push_back(line);
          at = end + 1;
        }
      return std::unexpected(CommandError{corrupt_exit, label + ": damaged, integrity_check found " + std::to_string(problems.size()) +
                                                            " problem(s), the first: " + (problems.empty() ? "?" : problems.front())});
    }
    auto version = read_version(db->get(), label, corrupt_exit);
    if (!version) return std::unexpected(version.error());
    facts.schema_version = *version;
    for (const char* table : kMainTables) {
      auto present = has_table(db->get(), table, label, corrupt_exit);
      if (!present) return std::unexpected(present.error());
      if (!*present) continue;
      auto count = column(db->get(), std::string("SELECT count(*) FROM \"") + table + "\"", label, corrupt_exit);
      if (!count) return std::unexpected(count.error());
      facts.rows.emplace_back(table, std::stoll(count->front()));
    }
  }
  std::error_code ec;
  facts.bytes = std::filesystem::file_size(path, ec);
  if (ec) return std::unexpected(CommandError{kExitFailure, label + ": " + ec.message()});
  return facts;
}

std::expected<int, CommandError> store_schema_version(const std::filesystem::path& path) {
  auto db = open_existing(path, "--db " + path.string(), kExitBadInput);
  if (!db) return std::unexpected(db.error());
  return read_version(db->get(), "--db " + path.string(), kExitBadInput);
}

std::expected<void, CommandError> vacuum_into(const std::filesystem::path& db_path, const std::filesystem::path& out) {
  const std::string label = "--db " + db_path.string();
  auto db = open_existing(db_path, label, kExitBadInput);
  if (!db) return std::unexpected(db.error());
  sqlite3_stmt* raw = nullptr;
  int rc = sqlite3_prepare_v2(db->get(), "VACUUM INTO ?1", -1, &raw, nullptr);
  std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)> stmt(raw, &sqlite3_finalize);
  if (rc != SQLITE_OK) return std::unexpected(sqlite_error(db->get(), rc, label + ": VACUUM INTO", kExitBadInput));
  const std::string target = out.string();
  sqlite3_bind_text(raw, 1, target.c_str(), static_cast<int>(target.size()), SQLITE_TRANSIENT);
  rc = sqlite3_step(raw);
  // A full disk or an unwritable directory fails here: the machine's failure, whatever SQLite calls it.
  if (rc != SQLITE_DONE) return std::unexpected(CommandError{kExitFailure, "VACUUM INTO " + target + ": " + sqlite3_errmsg(db->get())});
  return {};
}

std::expected<void, SettleRefusal> settle_for_replacement(const std::filesystem::path& path) {
  const std::string label = "--db " + path.string();
  auto db = open_existing(path, label, kExitBadInput);
  if (!db) return std::unexpected(SettleRefusal{false, db.error()});
  // Leaving WAL needs the only connection to the file: every other one (a running fayin serve keeps its
  // connections open, and with them a shared lock) makes this fail after the busy timeout. It checkpoints the
  // WAL into the file first, so the store moved aside holds every committed transaction.
  sqlite3_stmt* raw = nullptr;
  int rc = sqlite3_prepare_v2(db->get(), "PRAGMA journal_mode=DELETE", -1, &raw, nullptr);
  std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)> stmt(raw, &sqlite3_finalize);
  if (rc != SQLITE_OK) return std::unexpected(SettleRefusal{false, sqlite_error(db->get(), rc, label, kExitBadInput)});
  rc = sqlite3_step(raw);
  const auto* mode = rc == SQLITE_ROW ? reinterpret_cast<const char*>(sqlite3_column_text(raw, 0)) : nullptr;
  const int primary = rc & 0xff;
  const bool in_use = primary == SQLITE_BUSY || primary == SQLITE_LOCKED || (mode && std::strcmp(mode, "delete") != 0);
  if (in_use)
    return std::unexpected(SettleRefusal{true, CommandError{kExitBadInput, label + ": the store is open in another process (a running "
                                                                                   "fayin serve?); stop it first, nothing was changed"}});
  if (rc != SQLITE_ROW) return std::unexpected(SettleRefusal{false, sqlite_error(db->get(), rc, label + ": journal_mode", kExitBadInput)});
  return {};
}

std::expected<void, CommandError> rename_no_replace(const std::filesystem::path& from, const std::filesystem::path& to) {
  // renameat2(RENAME_NOREPLACE): atomic, and a file that appeared at `to` meanwhile is never overwritten.
  if (renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return {};
  const int e = errno;
  if (e == EEXIST) return std::unexpected(CommandError{kExitBadInput, to.string() + ": exists; it is never overwritten"});
  return std::unexpected(CommandError{kExitFailure, "rename " + from.string() + " to " + to.string() + ": " + std::strerror(e)});
}

std::expected<void, CommandError> sync_path(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::unexpected(CommandError{kExitFailure, path.string() + ": " + std::strerror(errno)});
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0) return std::unexpected(CommandError{kExitFailure, path.string() + ": fsync: " + std::strerror(e)});
  return {};
}

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

std::filesystem::path directory_of(const std::filesystem::path& path) {
  const std::filesystem::path parent = path.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

}  // namespace fayin::cli
