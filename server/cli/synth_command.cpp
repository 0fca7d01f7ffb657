// fayin synth TEXT: sensor trajectories of a text as CSV, JSON or an SVG plot.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "cli/synthesized_text.hpp"
#include "cli/timing_option.hpp"
#include "pipeline/utterance.hpp"
#include "report/trajectory_format.hpp"
#include "store/default_speaker.hpp"

namespace fayin::cli {
using namespace report;
namespace {

struct SynthArgs {
  std::string text;
  std::string speaker = std::string(store::kDefaultSpeakerId);
  std::string model = "cm";
  double fps = 100.0;
  std::string format = "csv";
  std::string out_path;
  std::string timing = "espeak";
  double rate = 1.0;
  double epsilon = 0.22;
  double c = 2.0;
  std::string eq1_axes = "xz";
  std::string eq1_scope = "phoneme";
  std::string db = kDefaultDbPath;
};

CommandResult run_synth(const SynthArgs& a, std::ostream& out, std::ostream& err) {
  auto model = synth::parse_model(a.model);
  if (!model) return std::unexpected(CommandError{kExitBadInput, "--model: " + model.error()});
  auto format = parse_trajectory_format(a.format);
  if (!format) return std::unexpected(CommandError{kExitBadInput, "--format: " + format.error()});
  const auto timing = parse_timing(a.timing);
  if (!timing) return std::unexpected(timing.error());

  pipeline::UtteranceRequest request;
  request.text = a.text;
  request.timing = *timing;
  request.rate = a.rate;
  const auto eq1_axes = parse_eq1_axes(a.eq1_axes);
  if (!eq1_axes) return std::unexpected(eq1_axes.error());
  const auto eq1_scope = parse_eq1_scope(a.eq1_scope);
  if (!eq1_scope) return std::unexpected(eq1_scope.error());
  request.synthesis = {*model, a.fps, {a.c, a.epsilon, *eq1_axes, *eq1_scope}};
  auto synthesized = synthesize_text(request, a.db, a.speaker, err);
  if (!synthesized) return std::unexpected(synthesized.error());

  std::ofstream file;
  if (!a.out_path.empty()) {
    file.open(a.out_path, std::ios::binary | std::ios::trunc);
    if (!file) return std::unexpected(CommandError{kExitFailure, "--out: " + a.out_path + ": " + std::strerror(errno)});
  }
  std::ostream& sink = a.out_path.empty() ? out : file;
  const TrajectoryReport report{synthesized->utterance, synthesized->speaker, a.text, *model};
  switch (*format) {
    case TrajectoryFormat::csv: write_csv(sink, report); break;
    case TrajectoryFormat::json: write_json(sink, report); break;
    case TrajectoryFormat::svg: write_svg(sink, report); break;
  }
  sink.flush();
  if (!sink)
    return std::unexpected(
        CommandError{kExitFailure, (a.out_path.empty() ? std::string("standard output") : "--out: " + a.out_path) + ": write failed"});
  return {};
}

}  // namespace

void add_synth_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<SynthArgs>(
      app, action, "synth", "Synthesize the sensor trajectories of a text (pinyin with tone marks or numbers, or Hanzi)", run_synth);
  add_text_argument(cmd, args->text);
  add_speaker_option(cmd, args->speaker);
  add_model_option(cmd, args->model, "Coarticulation model: paper (eqs. 1-4 as printed) or cm (normalized, per-sensor dominance)");
  cmd->add_option("--fps", args->fps, "Frames per second, (0, 1000]")->capture_default_str();
  cmd->add_option("--format", args->format, "Output: csv, json, or svg (a plot)")->capture_default_str();
  cmd->add_option("--out", args->out_path, "Write to this file instead of standard output");
  add_timing_option(cmd, args->timing,
                    "Phoneme times: espeak (espeak-ng's phoneme events, as `fayin say` speaks them) or table (default durations)");
  cmd->add_option("--rate", args->rate,
                  "Speaking-rate factor, 1 = espeak's 175 words per minute: [0.46, 2.57] with espeak timing, [0.25, 4] with table")
      ->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon, "Dominance at a segment's start and end (eq. 3), [0.01, 0.9]")->capture_default_str();
  add_eq1_axes_option(cmd, args->eq1_axes);
  add_eq1_scope_option(cmd, args->eq1_scope);
  cmd->add_option("--c", args->c, "Dominance exponent (eq. 2), [0.5, 8]")->capture_default_str();
  add_db_option(cmd, args->db);
}

}  // namespace fayin::cli
