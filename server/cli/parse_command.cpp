// fayin parse TEXT: how the front end reads a text (syllables, initials, finals, tones, phonemes).
// fayin parse --pinyin - reads one text per line of standard input and writes each one's tone-numbered pinyin
// on a line of its own (what the readings test compares with an independent reader, docs/readings.md).
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <ostream>

#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "text/front_end.hpp"
#include "text/text_error.hpp"

namespace fayin::cli {
namespace {

struct ParseArgs {
  std::string text;
  bool pinyin_only = false;
};

void write_table(const std::vector<text::Syllable>& syllables, std::ostream& out) {
  out << "# source\tpinyin\tinitial\tfinal\ttone\tphonemes\n";
  for (const text::Syllable& s : syllables) {
    std::string phonemes;
    for (const std::string& p : s.phonemes) phonemes += (phonemes.empty() ? "" : " ") + p;
    out << fmt::format("{}\t{}\t{}\t{}\t{}\t{}\n", s.source, s.pinyin, s.initial.empty() ? "-" : s.initial, s.final_name, s.tone, phonemes);
  }
}

// One text; `where` prefixes an error ("line 3: ") when the text came from standard input.
CommandResult parse_one(const std::string& input, const std::string& where, const ParseArgs& args, std::ostream& out) {
  auto syllables = text::parse_text(input);
  if (!syllables) return std::unexpected(CommandError{kExitBadInput, where + text::format_error(syllables.error())});
  if (args.pinyin_only) {
    out << text::to_tone_numbered(*syllables) << '\n';
  } else {
    write_table(*syllables, out);
  }
  return {};
}

CommandResult run_parse(const ParseArgs& args, std::ostream& out, std::ostream&) {
  if (args.text != "-") return parse_one(args.text, "", args, out);
  std::size_t number = 0;
  for (std::string line; std::getline(std::cin, line);) {
    ++number;
    if (auto parsed = parse_one(line, fmt::format("standard input, line {}: ", number), args, out); !parsed) return parsed;
  }
  return {};
}

}  // namespace

void add_parse_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<ParseArgs>(
      app, action, "parse", "Show how a text decomposes into syllables, initials, finals, tones and phonemes", run_parse);
  cmd->add_option("text", args->text, "The text, e.g. \"你好 ma5\"; - reads one text per line of standard input")->required();
  cmd->add_flag("--pinyin", args->pinyin_only, "Print only the tone-numbered pinyin, one line per text");
}

}  // namespace fayin::cli
