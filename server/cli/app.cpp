#include "cli/app.hpp"

#include <CLI/CLI.hpp>
#include <cctype>
#include <ostream>
#include <string>

#include "cli/command.hpp"

namespace fayin::cli {

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"fayin: Mandarin articulatory animation for hearing-impaired children (tele-rehabilitation)", "fayin"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fayin 0.1.0");
  Action action;
  add_synth_command(app, action);
  add_say_command(app, action);
  add_parse_command(app, action);
  add_head_command(app, action);
  add_import_command(app, action);
  add_eval_command(app, action);
  add_deform_command(app, action);
  add_serve_command(app, action);
  add_user_command(app, action);
  add_render_command(app, action);
  add_legibility_command(app, action);
  add_backup_command(app, action);
  add_restore_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    // The help of the subcommand that was asked (fayin synth --help), else the overview.
    const auto chosen = app.get_subcommands();
    out << (chosen.empty() ? app.help() : chosen.back()->help());
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion& v) {
    out << v.what() << '\n';
    return 0;
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      err << "fayin: unknown subcommand '" << argv[1] << "' (see fayin --help)\n";
      return kExitBadInput;
    }
    std::string message = e.what();
    if (!message.empty()) message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
    err << "fayin: " << message << " (see fayin --help)\n";
    return kExitBadInput;
  }
  if (!action) return kExitBadInput;
  CommandResult result = action(out, err);
  // Output that did not reach its reader (a full disk, a closed pipe) is a failure, never a silent success.
  if (result && !out.flush()) result = std::unexpected(CommandError{kExitFailure, "standard output: write failed"});
  if (result) return 0;
  err << "fayin: " << result.error().message << '\n';
  return result.error().exit_code;
}

}  // namespace fayin::cli
