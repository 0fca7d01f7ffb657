// fayin backup --db PATH --out FILE: an online copy of the store (docs/operations.md). VACUUM INTO reads one
// consistent snapshot in a single read transaction, so a server writing to the same store (WAL) goes on; the
// copy is written beside FILE, checked (integrity_check, schema version), synced, and only then renamed to FILE,
// so FILE either does not exist or is a whole, checked backup.
#include <unistd.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include "cli/command.hpp"
#include "cli/store_file.hpp"
#include "cli/subcommand.hpp"

namespace fayin::cli {
namespace {

struct BackupArgs {
  std::string db = kDefaultDbPath;
  std::string out;
};

std::string rows_line(const StoreFacts& facts) {
  std::string line;
  for (const auto& [table, count] : facts.rows) line += fmt::format("{}{} {}", line.empty() ? "" : ", ", table, count);
  return line;
}

CommandResult run_backup(const BackupArgs& a, std::ostream& out, std::ostream&) {
  namespace fs = std::filesystem;
  const fs::path db = a.db, target = a.out;
  std::error_code ec;
  // symlink_status: a dangling link at --out is something there too.
  if (fs::symlink_status(target, ec).type() != fs::file_type::not_found)
    return std::unexpected(CommandError{kExitBadInput, "--out " + a.out + ": exists; a backup never overwrites a file"});
  if (!fs::is_directory(directory_of(target), ec))
    return std::unexpected(
        CommandError{kExitBadInput, "--out " + a.out + ": directory " + directory_of(target).string() + " does not exist"});
  if (!fs::is_regular_file(db, ec)) return std::unexpected(CommandError{kExitBadInput, "--db " + a.db + ": no such store"});
  if (auto version = store_schema_version(db); !version) return std::unexpected(version.error());

  // Same directory as --out, so the final rename stays on one file system; the name is not *.db, so
  // deploy/backup.sh never counts or prunes a copy still being written.
  const fs::path partial = target.string() + fmt::format(".partial-{}", ::getpid());
  fs::remove(partial, ec);
  const auto discard = [&partial] {
    std::error_code ignored;
    fs::remove(partial, ignored);
    fs::remove(partial.string() + "-journal", ignored);
  };
  if (auto ok = vacuum_into(db, partial); !ok) {
    discard();
    return ok;
  }
  // A snapshot of a sound store that fails its own check is a failure of the disk it was written to.
  auto facts = check_copy(partial, "backup " + partial.string(), kExitFailure);
  if (!facts) {
    discard();
    return std::unexpected(facts.error());
  }
  if (auto ok = sync_path(partial); !ok) {
    discard();
    return ok;
  }
  if (auto ok = rename_no_replace(partial, target); !ok) {
    discard();
    return std::unexpected(CommandError{ok.error().exit_code, "--out " + ok.error().message});
  }
  if (auto ok = sync_path(directory_of(target)); !ok) return ok;
  out << "backup: " << a.db << " -> " << a.out << '\n'
      << "bytes: " << facts->bytes << '\n'
      << "schema version: " << facts->schema_version << '\n'
      << "integrity_check: ok\n"
      << "rows: " << rows_line(*facts) << '\n';
  return {};
}

}  // namespace

void add_backup_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<BackupArgs>(
      app, action, "backup", "Copy the store online (VACUUM INTO) into a new file, checked; a server may keep running", run_backup);
  add_db_option(cmd, args->db, "SQLite store to copy (must exist)");
  cmd->add_option("--out", args->out, "The backup file to write; refused when it exists")->required();
  cmd->footer(
      "Prints the file's size, schema version, integrity_check and the row counts of the main tables.\n"
      "Exit 2: --out exists, --db missing or not a fayin store; 1: the copy could not be written or failed its check.");
}

}  // namespace fayin::cli
