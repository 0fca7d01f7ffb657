#pragma once
// --timing espeak|table, as every subcommand that synthesizes reads it.
#include <CLI/CLI.hpp>
#include <expected>
#include <string>

#include "cli/command.hpp"
#include "pipeline/utterance.hpp"

namespace fayin::cli {

inline constexpr const char* kTimingHelp = "Phoneme times: espeak or table (default durations)";

// --timing NAME (default its Args' value), read by parse_timing.
inline CLI::Option* add_timing_option(CLI::App* cmd, std::string& timing, const std::string& help = kTimingHelp) {
  return cmd->add_option("--timing", timing, help)->capture_default_str();
}

inline std::expected<pipeline::TimingSource, CommandError> parse_timing(const std::string& timing) {
  if (timing == "espeak") return pipeline::TimingSource::espeak;
  if (timing == "table") return pipeline::TimingSource::table;
  return std::unexpected(CommandError{kExitBadInput, "--timing: '" + timing + "' is not one of espeak, table"});
}

}  // namespace fayin::cli
