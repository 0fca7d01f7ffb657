#pragma once
// --timing espeak|table, as every subcommand that synthesizes reads it.
#include <expected>
#include <string>

#include "cli/command.hpp"
#include "pipeline/utterance.hpp"

namespace fayin::cli {

inline std::expected<pipeline::TimingSource, CommandError> parse_timing(const std::string& timing) {
  if (timing == "espeak") return pipeline::TimingSource::espeak;
  if (timing == "table") return pipeline::TimingSource::table;
  return std::unexpected(CommandError{kExitBadInput, "--timing: '" + timing + "' is not one of espeak, table"});
}

}  // namespace fayin::cli
