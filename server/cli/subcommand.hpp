#pragma once
// What every subcommand's registration shares: the subcommand with its arguments and action, its --db option,
// and the options of the commands that synthesize a text.
#include <CLI/CLI.hpp>
#include <expected>
#include <memory>
#include <ostream>
#include <string>
#include <utility>

#include "cli/command.hpp"
#include "synth/dominance.hpp"

namespace fayin::cli {

inline constexpr const char* kStoreHelp = "SQLite store; created and migrated when new";
inline constexpr const char* kHeadStoreHelp = "SQLite store (speakers, cached head weights); created and migrated when new";
inline constexpr const char* kModelHelp = "Coarticulation model: paper or cm";

// --db PATH (default fayin.db), with what the subcommand does with the store.
inline CLI::Option* add_db_option(CLI::App* cmd, std::string& db, const std::string& help = kStoreHelp) {
  return cmd->add_option("--db", db, help)->capture_default_str();
}

// When cmd is chosen, action becomes run(*args, out, err).
template <typename Args, typename Run>
void set_action(CLI::App* cmd, Action& action, std::shared_ptr<Args> args, Run run) {
  cmd->callback([args, run, &action] { action = [args, run](std::ostream& out, std::ostream& err) { return run(*args, out, err); }; });
}

// The subcommand name of parent and the Args its options are to fill; when it is chosen, action becomes
// run(args, out, err).
template <typename Args, typename Run>
std::pair<CLI::App*, std::shared_ptr<Args>> add_subcommand(CLI::App& parent, Action& action, const std::string& name,
                                                           const std::string& description, Run run) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand(name, description);
  set_action(cmd, action, args, run);
  return {cmd, args};
}

// The TEXT a subcommand synthesizes or speaks.
inline CLI::Option* add_text_argument(CLI::App* cmd, std::string& text) {
  return cmd->add_option("text", text, "The text, e.g. \"zhī chī\", \"zhi1 chi1\" or \"知吃\"")->required();
}

// --speaker ID (default its Args' value), a speaker in the store.
inline CLI::Option* add_speaker_option(CLI::App* cmd, std::string& speaker) {
  return cmd->add_option("--speaker", speaker, "Speaker id in the store")->capture_default_str();
}

// --model NAME (default its Args' value).
inline CLI::Option* add_model_option(CLI::App* cmd, std::string& model, const std::string& help = kModelHelp) {
  return cmd->add_option("--model", model, help)->capture_default_str();
}

// --eq1-axes xz|xyz (default its Args' value): the axes of eq. 1's |R_p| (synth/dominance.hpp NormAxes).
inline CLI::Option* add_eq1_axes_option(CLI::App* cmd, std::string& axes) {
  return cmd
      ->add_option("--eq1-axes", axes,
                   "Axes of eq. 1's displacement norm |R_p| (the paper model's amplitudes): xz, as the paper synthesizes, or xyz")
      ->capture_default_str();
}

// --eq1-scope phoneme|sensor (default its Args' value): one eq. 1 amplitude per phoneme, or per phoneme and sensor.
inline CLI::Option* add_eq1_scope_option(CLI::App* cmd, std::string& scope) {
  return cmd
      ->add_option("--eq1-scope", scope,
                   "The paper model's eq. 1 amplitude per phoneme (one for every sensor, as printed) or per phoneme and sensor "
                   "(from that sensor's displacement, as the paper's Fig. 3 plots one sensor's dominance)")
      ->capture_default_str();
}

// The parsed --eq1-scope, or the one-line error naming it.
inline std::expected<synth::Eq1Scope, CommandError> parse_eq1_scope(const std::string& scope) {
  if (auto s = synth::parse_eq1_scope(scope)) return *s;
  return std::unexpected(CommandError{kExitBadInput, "--eq1-scope: '" + scope + "' is not one of phoneme, sensor"});
}

// The parsed --eq1-axes, or the one-line error naming it.
inline std::expected<synth::NormAxes, CommandError> parse_eq1_axes(const std::string& axes) {
  if (auto a = synth::parse_norm_axes(axes)) return *a;
  return std::unexpected(CommandError{kExitBadInput, "--eq1-axes: '" + axes + "' is not one of xz, xyz"});
}

}  // namespace fayin::cli
