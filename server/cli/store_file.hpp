#pragma once
// A store file as `fayin backup` and `fayin restore` handle it (docs/operations.md): opened with SQLite's own
// API, never created, because store::Database::open would create a missing file and switch a copy to WAL.
#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cli/command.hpp"

namespace fayin::cli {

// What a checked copy holds.
struct StoreFacts {
  std::uintmax_t bytes = 0;
  int schema_version = 0;
  std::vector<std::pair<std::string, std::int64_t>> rows;  // table, row count: the main kinds of record present
};

// The newest migration compiled into this binary: a store of a newer version was written by a newer fayin.
int newest_schema_version();

// Checks the copy at path, named label in messages: it becomes one self-contained file (journal_mode=DELETE,
// no -wal beside it), PRAGMA integrity_check answers ok, and it is a fayin store (schema_migrations). A file
// that is not SQLite, is damaged or fails the check is refused with corrupt_exit; a failure to read it is 1.
std::expected<StoreFacts, CommandError> check_copy(const std::filesystem::path& path, const std::string& label, int corrupt_exit);

// Opens an existing store and reads its schema version without changing it: 2 when it is not a fayin store.
std::expected<int, CommandError> store_schema_version(const std::filesystem::path& path);

// Writes a consistent snapshot of the store at db into out (VACUUM INTO, one read transaction: writers on
// other connections go on). out must not exist.
std::expected<void, CommandError> vacuum_into(const std::filesystem::path& db, const std::filesystem::path& out);

// Why a store could not be made ready to be replaced: another process holds it, or SQLite cannot open it.
struct SettleRefusal {
  bool in_use = false;
  CommandError error;
};

// Makes the store at path ready to be moved aside: refused (exit 2) while another connection holds it (a
// running server), else its WAL is checkpointed and it becomes one file with no -wal or -shm left.
std::expected<void, SettleRefusal> settle_for_replacement(const std::filesystem::path& path);

// rename(2) that never replaces: an existing to is refused with exit 2.
std::expected<void, CommandError> rename_no_replace(const std::filesystem::path& from, const std::filesystem::path& to);

// fsync(2) of a file or a directory, so that a backup or a restored store survives a power cut once reported.
std::expected<void, CommandError> sync_path(const std::filesystem::path& path);

// "20261213T121700Z": the UTC time, sortable, for file names.
std::string utc_stamp();

// The directory a path lives in ("." for a bare name).
std::filesystem::path directory_of(const std::filesystem::path& path);

}  // namespace fayin::cli
