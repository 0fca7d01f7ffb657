#pragma once
// The two lines every subcommand's registration ends with: its --db option and the action that runs it.
#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>
#include <string>

#include "cli/command.hpp"

namespace fayin::cli {

inline constexpr const char* kStoreHelp = "SQLite store; created and migrated when new";

// --db PATH (default fayin.db), with what the subcommand does with the store.
inline CLI::Option* add_db_option(CLI::App* cmd, std::string& db, const std::string& help = kStoreHelp) {
  return cmd->add_option("--db", db, help)->capture_default_str();
}

// When cmd is chosen, action becomes run(*args, out, err).
template <typename Args, typename Run>
void set_action(CLI::App* cmd, Action& action, std::shared_ptr<Args> args, Run run) {
  cmd->callback([args, run, &action] { action = [args, run](std::ostream& out, std::ostream& err) { return run(*args, out, err); }; });
}

}  // namespace fayin::cli
