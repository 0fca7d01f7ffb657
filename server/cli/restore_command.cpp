// fayin restore --from FILE --db PATH: puts a backup in place of the store (docs/operations.md). The backup is
// copied beside PATH and checked there (integrity_check; a fayin store; a schema version this binary knows);
// the store it replaces must not be open in any other process (a running server), is checkpointed into one
// file and kept as PATH.before-restore-<UTC time>; the copy is renamed to PATH and migrated forward. Nothing
// changes until every check has passed.
#include <unistd.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/store_file.hpp"
#include "cli/subcommand.hpp"
#include "store/default_speaker.hpp"
#include "store/migrations.hpp"

namespace fayin::cli {
namespace {

namespace fs = std::filesystem;

struct RestoreArgs {
  std::string from;
  std::string db = kDefaultDbPath;
  bool force = false;
};

// SQLite's companions of a store: its write-ahead log and the log's shared-memory index.
constexpr const char* kCompanions[] = {"-wal", "-shm", "-journal"};

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found;
}

// PATH.before-restore-20261213T121700Z, or with -2, -3 ... when a restore ran in the same second.
fs::path aside_name(const fs::path& db) {
  const std::string base = db.string() + ".before-restore-" + utc_stamp();
  fs::path candidate = base;
  for (int n = 2; present(candidate) && n < 1000; ++n) candidate = base + "-" + std::to_string(n);
  return candidate;
}

// Moves the store at db aside. Normally it is settled first (refused while open elsewhere; WAL folded in), so
// one file moves. With force a store SQLite cannot open (damaged) moves as it is, its -wal and -shm renamed
// beside it under the same new name, which is where SQLite looks for them when the kept copy is opened.
std::expected<fs::path, CommandError> move_aside(const fs::path& db, bool force, std::vector<std::string>& notes) {
  if (auto settled = settle_for_replacement(db); !settled) {
    const CommandError& e = settled.error().error;
    if (settled.error().in_use) return std::unexpected(e);
    if (!force)
      return std::unexpected(CommandError{e.exit_code, e.message + " (a store that cannot be opened is replaced only with --force, "
                                                                   "the server stopped)"});
    notes.push_back("the replaced store could not be opened (" + e.message + "); moved as it was (--force)");
  }
  const fs::path aside = aside_name(db);
  if (auto ok = rename_no_replace(db, aside); !ok) return std::unexpected(ok.error());
  for (const char* suffix : kCompanions) {
    const fs::path companion = db.string() + suffix;
    if (!present(companion)) continue;
    // Settled, a store leaves no companions; any still there belong to the old file and must not meet the
    // restored one (SQLite would replay a stale WAL into it). They go with the old file.
    if (auto ok = rename_no_replace(companion, aside.string() + suffix); !ok) return std::unexpected(ok.error());
    notes.push_back(fmt::format("moved {} to {}{}", companion.string(), aside.string(), suffix));
  }
  return aside;
}

CommandResult run_restore(const RestoreArgs& a, std::ostream& out, std::ostream&) {
  const fs::path from = a.from, db = a.db;
  std::error_code ec;
  if (!fs::is_regular_file(from, ec)) return std::unexpected(CommandError{kExitBadInput, "--from " + a.from + ": no such file"});
  if (!fs::is_directory(directory_of(db), ec))
    return std::unexpected(CommandError{kExitBadInput, "--db " + a.db + ": directory " + directory_of(db).string() + " does not exist"});
  const bool replacing = present(db);
  if (replacing && !fs::is_regular_file(db, ec)) return std::unexpected(CommandError{kExitBadInput, "--db " + a.db + ": is not a file"});
  if (replacing && fs::equivalent(from, db, ec))
    return std::unexpected(CommandError{kExitBadInput, "--from " + a.from + ": is the store --db names; restore a copy"});

  // The copy that will become the store, checked where it will live (same file system: a rename installs it).
  const fs::path partial = db.string() + fmt::format(".restore-{}.partial", ::getpid());
  const auto discard = [&partial] {
    std::error_code ignored;
    fs::remove(partial, ignored);
    for (const char* suffix : kCompanions) fs::remove(partial.string() + suffix, ignored);
  };
  discard();
  if (!fs::copy_file(from, partial, ec)) {
    discard();
    return std::unexpected(CommandError{kExitFailure, "copy " + a.from + " to " + partial.string() + ": " + ec.message()});
  }
  auto facts = check_copy(partial, "--from " + a.from, kExitBadInput);
  if (!facts) {
    discard();
    return std::unexpected(facts.error());
  }
  const int newest = newest_schema_version();
  if (facts->schema_version > newest) {
    discard();
    return std::unexpected(CommandError{kExitBadInput, fmt::format("--from {}: schema version {} is newer than this fayin knows ({}); "
                                                                   "restore it with the fayin that wrote it",
                                                                   a.from, facts->schema_version, newest)});
  }
  if (auto ok = sync_path(partial); !ok) {
    discard();
    return ok;
  }

  std::vector<std::string> notes;
  fs::path aside;
  if (replacing) {
    auto moved = move_aside(db, a.force, notes);
    if (!moved) {
      discard();
      return std::unexpected(moved.error());
    }
    aside = *moved;
  } else {
    // No store, yet companions: left by a store deleted without them; SQLite would replay them into ours.
    for (const char* suffix : kCompanions) {
      const fs::path companion = db.string() + suffix;
      if (!present(companion)) continue;
      fs::remove(companion, ec);
      if (ec) {
        discard();
        return std::unexpected(CommandError{kExitFailure, companion.string() + ": stale, cannot remove: " + ec.message()});
      }
      notes.push_back("removed stale " + companion.string());
    }
  }
  if (auto ok = rename_no_replace(partial, db); !ok) {
    discard();
    return std::unexpected(
        CommandError{ok.error().exit_code, "--db " + ok.error().message + (replacing ? "; the old store is " + aside.string() : "")});
  }
  if (auto ok = sync_path(directory_of(db)); !ok) return ok;

  // Forward-only migrations, one transaction each, as every start applies them.
  auto opened = store::open_store(db);
  if (!opened) {
    return std::unexpected(CommandError{kExitFailure, opened.error().message + (replacing ? "; the old store is " + aside.string() : "")});
  }
  auto version = store::schema_version(*opened);
  if (!version) return std::unexpected(CommandError{kExitFailure, version.error().message});

  out << "restore: " << a.from << " -> " << a.db << '\n'
      << "bytes: " << facts->bytes << '\n'
      << "integrity_check: ok\n"
      << "schema version: " << facts->schema_version << " (now " << *version << ")\n";
  std::string rows;
  for (const auto& [table, count] : facts->rows) rows += fmt::format("{}{} {}", rows.empty() ? "" : ", ", table, count);
  out << "rows: " << rows << '\n';
  out << "previous store: " << (replacing ? aside.string() : "none") << '\n';
  for (const std::string& note : notes) out << "note: " << note << '\n';
  return {};
}

}  // namespace

void add_restore_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<RestoreArgs>(
      app, action, "restore", "Replace the store by a backup (checked), keeping the old store beside it; the server must be stopped",
      run_restore);
  cmd->add_option("--from", args->from, "Backup file written by fayin backup (it is copied, never changed)")->required();
  add_db_option(cmd, args->db, "The store to replace (or create)");
  cmd->add_flag("--force", args->force,
                "Replace a store SQLite cannot open (damaged) as it is; a store open in another process is refused even so");
  cmd->footer(
      "Refused (exit 2, nothing changed): --from missing, not SQLite, damaged (integrity_check), not a fayin store, or of a\n"
      "schema version newer than this fayin; --db open in another process (a running server). The replaced store is kept\n"
      "as PATH.before-restore-<UTC time>; the restored one is migrated forward to this fayin's schema.");
}

}  // namespace fayin::cli
