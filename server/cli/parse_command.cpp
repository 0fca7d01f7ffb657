// fayin parse TEXT: how the front end reads a text (syllables, initials, finals, tones, phonemes).
// fayin parse --pinyin - reads one text per line of standard input and writes each one's tone-numbered pinyin
// on a line of its own (what the readings test compares with an independent reader, docs/readings.md).
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>
#include <ostream>

#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "text/front_end.hpp"
#include "text/hanzi.hpp"
#include "text/text_error.hpp"
#include "text/utf8.hpp"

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

bool has_hanzi(std::string_view input) {
  const auto decoded = text::decode_utf8(input);
  return decoded && std::ranges::any_of(*decoded, [](const text::CodePoint& c) { return text::is_hanzi(c.value); });
}

// One line on stderr when the words were read without CC-CEDICT (docs/readings.md): the readings differ.
void note_words_source(std::ostream& err) {
  const auto dictionary = text::default_hanzi_dictionary();
  if (dictionary && !(*dictionary)->words_note().empty()) err << "fayin parse: note: " << (*dictionary)->words_note() << '\n';
}

// One text; `where` prefixes an error ("line 3: ") when the text came from standard input.
CommandResult parse_one(const std::string& input, const std::string& where, const ParseArgs& args, std::ostream& out, bool& hanzi) {
  hanzi = hanzi || has_hanzi(input);
  auto syllables = text::parse_text(input);
  if (!syllables) return std::unexpected(CommandError{kExitBadInput, where + text::format_error(syllables.error())});
  if (args.pinyin_only) {
    out << text::to_tone_numbered(*syllables) << '\n';
  } else {
    write_table(*syllables, out);
  }
  return {};
}

CommandResult run_parse(const ParseArgs& args, std::ostream& out, std::ostream& err) {
  bool hanzi = false;
  if (args.text != "-") {
    auto parsed = parse_one(args.text, "", args, out, hanzi);
    if (parsed && hanzi) note_words_source(err);
    return parsed;
  }
  std::size_t number = 0;
  for (std::string line; std::getline(std::cin, line);) {
    ++number;
    if (auto parsed = parse_one(line, fmt::format("standard input, line {}: ", number), args, out, hanzi); !parsed) return parsed;
  }
  if (hanzi) note_words_source(err);
  return {};
}

}  // namespace

void add_parse_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<ParseArgs>(
      app, action, "parse", "Show how a text decomposes into syllables, initials, finals, tones and phonemes", run_parse);
  cmd->add_option("text", args->text, "The text, e.g. \"你好 ma5\"; - reads one text per line of standard input")->required();
  cmd->add_flag("--pinyin", args->pinyin_only, "Print only the tone-numbered pinyin, one line per text");
  cmd->footer(
      "Hanzi are read by word from terra_pinyin, CC-CEDICT and npm pinyin's phrases, checked against Unihan's mainland standard "
      "(docs/readings.md). FAYIN_CEDICT names CC-CEDICT's file (default " +
      text::built_in_cedict_path().string() + ") and FAYIN_PHRASES npm pinyin's (default " + text::built_in_phrases_path().string() +
      "), both of which deploy/install.sh installs; without one the words are read without it, with a note on stderr; "
      "=off leaves it out. Every subcommand that reads a text reads it so.");
}

}  // namespace fayin::cli
