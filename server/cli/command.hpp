#pragma once
// What every subcommand shares: its outcome type and the store option.
#include <expected>
#include <functional>
#include <iosfwd>
#include <string>

namespace CLI {
class App;
}

namespace fayin::cli {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailure = 1;

struct CommandError {
  int exit_code = kExitBadInput;
  std::string message;  // one lower-case line naming the input and the problem
};

using CommandResult = std::expected<void, CommandError>;
// A registered subcommand's action, run after parsing succeeded.
using Action = std::function<CommandResult(std::ostream& out, std::ostream& err)>;

inline constexpr const char* kDefaultDbPath = "fayin.db";

// Each adds its subcommand to app and sets action to run it when that subcommand is chosen.
void add_synth_command(CLI::App& app, Action& action);
void add_say_command(CLI::App& app, Action& action);
void add_parse_command(CLI::App& app, Action& action);
void add_head_command(CLI::App& app, Action& action);
void add_import_command(CLI::App& app, Action& action);
void add_eval_command(CLI::App& app, Action& action);
void add_deform_command(CLI::App& app, Action& action);
void add_serve_command(CLI::App& app, Action& action);
void add_user_command(CLI::App& app, Action& action);
void add_render_command(CLI::App& app, Action& action);
void add_legibility_command(CLI::App& app, Action& action);
void add_backup_command(CLI::App& app, Action& action);
void add_restore_command(CLI::App& app, Action& action);

}  // namespace fayin::cli
