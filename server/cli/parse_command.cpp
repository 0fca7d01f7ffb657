// fayin parse TEXT: how the front end reads a text (syllables, initials, finals, tones, phonemes).
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>

#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "text/front_end.hpp"
#include "text/text_error.hpp"

namespace fayin::cli {
namespace {

CommandResult run_parse(const std::string& input, std::ostream& out, std::ostream&) {
  auto syllables = text::parse_text(input);
  if (!syllables) return std::unexpected(CommandError{kExitBadInput, text::format_error(syllables.error())});
  out << "# source\tpinyin\tinitial\tfinal\ttone\tphonemes\n";
  for (const text::Syllable& s : *syllables) {
    std::string phonemes;
    for (const std::string& p : s.phonemes) phonemes += (phonemes.empty() ? "" : " ") + p;
    out << fmt::format("{}\t{}\t{}\t{}\t{}\t{}\n", s.source, s.pinyin, s.initial.empty() ? "-" : s.initial, s.final_name, s.tone, phonemes);
  }
  return {};
}

}  // namespace

void add_parse_command(CLI::App& app, Action& action) {
  auto [cmd, input] = add_subcommand<std::string>(
      app, action, "parse", "Show how a text decomposes into syllables, initials, finals, tones and phonemes", run_parse);
  cmd->add_option("text", *input, "The text, e.g. \"你好 ma5\"")->required();
}

}  // namespace fayin::cli
