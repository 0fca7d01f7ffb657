// fayin say TEXT --out clip.wav: Mandarin speech from espeak-ng, and the phoneme timeline that drives the
// animation of the same text.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>

#include "audio/wav.hpp"
#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "pipeline/utterance.hpp"

namespace fayin::cli {
namespace {

struct SayArgs {
  std::string text;
  std::string out_path;
  double rate = 1.0;
};

CommandResult run_say(const SayArgs& a, std::ostream& out, std::ostream&) {
  pipeline::UtteranceRequest request;
  request.text = a.text;
  request.rate = a.rate;
  auto utterance = pipeline::speak_utterance(request);
  if (!utterance)
    return std::unexpected(CommandError{utterance.error().bad_input ? kExitBadInput : kExitFailure, utterance.error().message});
  if (auto ok = audio::write_wav(a.out_path, *utterance->audio); !ok)
    return std::unexpected(CommandError{kExitFailure, "--out: " + ok.error()});
  out << fmt::format("# {}: {:.3f} s, {} Hz; phoneme timeline (espeak-ng events): phoneme start_s end_s syllable pinyin\n", a.out_path,
                     audio::duration_s(*utterance->audio), utterance->audio->sample_rate_hz);
  for (const synth::TimedPhoneme& p : utterance->timeline.phonemes)
    out << fmt::format("{}\t{:.3f}\t{:.3f}\t{}\t{}\n", p.phoneme, p.start_s, p.end_s, p.syllable,
                       utterance->syllables[static_cast<std::size_t>(p.syllable)].pinyin);
  return {};
}

}  // namespace

void add_say_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<SayArgs>(
      app, action, "say", "Speak a text with espeak-ng (voice cmn-latn-pinyin) into a WAV file and print its phoneme timeline", run_say);
  add_text_argument(cmd, args->text);
  cmd->add_option("--out", args->out_path, "WAV file to write (16-bit mono)")->required();
  cmd->add_option("--rate", args->rate, "Speaking-rate factor, [0.46, 2.57]; 1 = 175 words per minute")->capture_default_str();
}

}  // namespace fayin::cli
