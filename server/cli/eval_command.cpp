// fayin eval --speaker NAME: RMS (eq. 5) of synthesis against the speaker's stored recordings, laid out like
// the paper's Table 1, and optionally the paper's Fig. 3 as an SVG.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "ema/evaluate.hpp"
#include "report/svg.hpp"
#include "store/default_speaker.hpp"
#include "store/recordings.hpp"
#include "store/speakers.hpp"

namespace fayin::cli {
using report::xml_escape;
namespace {

struct EvalArgs {
  std::string speaker;
  std::string model = "cm";
  std::string protocol = "held-out";
  std::string reference = "none";
  std::string split = "by-phone";
  std::string format = "text";
  std::string plot;
  std::string utterance;
  std::string sensor;
  std::string axis = "z";
  double epsilon = 0.22;
  double c = 2.0;
  std::string eq1_axes = "xz";
  std::string eq1_scope = "phoneme";
  std::string db = kDefaultDbPath;
};

constexpr std::string_view kComparability =
    "these recordings are not Mandarin (phone set {}); the figures are not comparable with the paper's Mandarin Table 1 "
    "(0.27-2.70 mm, mean 1.12 mm over the table; its text says 1.25)";
constexpr std::size_t kMinUtteranceColumn = 16;  // "utterance" plus room; widened to the longest name

std::string comparability(const std::string& phone_set) {
  if (phone_set == "mandarin")
    return "Mandarin recordings; the paper's Table 1 reports 0.27-2.70 mm, mean 1.12 mm over the table (its text says 1.25)";
  return fmt::format(fmt::runtime(kComparability), phone_set);
}

// Columns: every present sensor x every present axis, x and z first as in the paper.
std::vector<std::pair<int, int>> columns_of(const ema::Evaluation& ev) {
  std::vector<std::pair<int, int>> cols;
  for (int s = 0; s < synth::kSensorCount; ++s) {
    bool present = false;
    std::array<bool, 3> axes{};
    for (const ema::UtteranceRms& u : ev.utterances) {
      present = present || u.present[static_cast<std::size_t>(s)];
      for (int a = 0; a < 3; ++a)
        axes[static_cast<std::size_t>(a)] = axes[static_cast<std::size_t>(a)] || u.axis_present[static_cast<std::size_t>(a)];
    }
    if (!present) continue;
    for (int a : {0, 2, 1})
      if (axes[static_cast<std::size_t>(a)]) cols.emplace_back(s, a);
  }
  return cols;
}

std::string column_name(std::pair<int, int> c) {
  const synth::SensorInfo& info = synth::articulatory_sensors()[static_cast<std::size_t>(c.first)];
  return fmt::format("{}.{}", info.label, synth::kAxisNames[c.second]);
}

// The model, or the reference that replaced its forecast: "cm", "rest", "cm with own key poses".
std::string model_name(const ema::Evaluation& ev) {
  if (ev.reference == ema::Reference::rest) return "rest (reference)";
  if (ev.reference == ema::Reference::own_key_poses) return std::string(synth::to_string(ev.model)) + " with own key poses (reference)";
  return std::string(synth::to_string(ev.model));
}

void write_text(std::ostream& out, const ema::Evaluation& ev, const synth::Speaker& speaker, const std::string& phone_set) {
  out << fmt::format("fayin eval: speaker {} ({}), model {}, {}, RMS (eq. 5) in mm over the scored frames of each recording\n", speaker.id,
                     synth::to_string(speaker.provenance), model_name(ev), ema::to_string(ev.protocol));
  out << "split: " << ev.split << '\n';
  if (!ev.unscored.empty()) {
    std::string phones;
    for (const std::string& u : ev.unscored) phones += (phones.empty() ? "" : ", ") + u;
    out << fmt::format("not scored ({} frames): held-out segments of phones with no training token: {}\n", ev.unscored_frames, phones);
  }
  out << "note: " << comparability(phone_set) << '\n';
  const auto cols = columns_of(ev);
  std::string missing;
  for (int s = 0; s < synth::kSensorCount; ++s) {
    const bool used = std::ranges::any_of(cols, [&](auto c) { return c.first == s; });
    if (!used)
      missing += std::string(missing.empty() ? "" : ", ") + std::string(synth::articulatory_sensors()[static_cast<std::size_t>(s)].role);
  }
  if (!missing.empty()) out << "not recorded (excluded): " << missing << '\n';
  out << "sensors: T1 tongue tip, T2 tongue body, T3 tongue root, L2 upper lip, L3 lower lip, L1 right corner, L4 left corner\n";
  std::size_t name_width = kMinUtteranceColumn;
  for (const ema::UtteranceRms& u : ev.utterances) name_width = std::max(name_width, u.name.size() + 2);
  out << fmt::format("{:<{}}{:>8}{:>8}", "utterance", name_width, "RMS", "speech");
  for (auto c : cols) out << fmt::format("{:>8}", column_name(c));
  out << '\n';
  for (const ema::UtteranceRms& u : ev.utterances) {
    out << fmt::format("{:<{}}{:>8.2f}{:>8.2f}", u.name, name_width, u.pooled_mm, u.speech_pooled_mm);
    for (auto c : cols) out << fmt::format("{:>8.2f}", u.rms_mm(c.first, c.second));
    out << '\n';
  }
  out << fmt::format(
      "mean {:.2f} mm, range {:.2f}-{:.2f} mm over utterances (RMS pooled over x and z of the recorded sensors);"
      " cells range {:.2f}-{:.2f} mm\n",
      ev.mean_mm, ev.min_mm, ev.max_mm, ev.cell_min_mm, ev.cell_max_mm);
  std::size_t frames = 0, speech = 0;
  for (const ema::UtteranceRms& u : ev.utterances) {
    frames += u.frames;
    speech += u.speech_frames;
  }
  out << fmt::format("scored frames: {}, {} of them in speech segments (mean {:.2f} mm, the speech column) and {} in silence\n", frames,
                     speech, ev.speech_mean_mm, frames - speech);
}

void write_csv(std::ostream& out, const ema::Evaluation& ev) {
  out << "utterance,model,protocol,sensor,label,axis,rms_mm,frames\n";
  const std::string_view protocol = ema::to_string(ev.protocol);
  for (const ema::UtteranceRms& u : ev.utterances) {
    for (auto c : columns_of(ev)) {
      const synth::SensorInfo& info = synth::articulatory_sensors()[static_cast<std::size_t>(c.first)];
      out << fmt::format("{},{},{},{},{},{},{:.4f},{}\n", u.name, model_name(ev), protocol, info.role, info.label,
                         synth::kAxisNames[c.second], u.rms_mm(c.first, c.second), u.frames);
    }
    out << fmt::format("{},{},{},all,all,xz,{:.4f},{}\n", u.name, model_name(ev), protocol, u.pooled_mm, u.frames);
  }
}

void write_json(std::ostream& out, const ema::Evaluation& ev, const synth::Speaker& speaker, const std::string& phone_set) {
  nlohmann::json doc;
  doc["speaker"] = speaker.id;
  doc["phone_set"] = phone_set;
  doc["model"] = synth::to_string(ev.model);
  doc["protocol"] = ema::to_string(ev.protocol);
  doc["reference"] = ema::to_string(ev.reference);
  doc["segment_split"] = ema::to_string(ev.segment_split);
  doc["split"] = ev.split;
  doc["unscored"] = ev.unscored;
  doc["unscored_frames"] = ev.unscored_frames;
  doc["note"] = comparability(phone_set);
  doc["units"] = "mm";
  nlohmann::json rows = nlohmann::json::array();
  for (const ema::UtteranceRms& u : ev.utterances) {
    nlohmann::json cells = nlohmann::json::object();
    for (auto c : columns_of(ev)) cells[column_name(c)] = std::round(u.rms_mm(c.first, c.second) * 1e4) / 1e4;
    rows.push_back({{"utterance", u.name},
                    {"frames", u.frames},
                    {"rms_mm", std::round(u.pooled_mm * 1e4) / 1e4},
                    {"speech_frames", u.speech_frames},
                    {"speech_rms_mm", std::round(u.speech_pooled_mm * 1e4) / 1e4},
                    {"cells", cells}});
  }
  doc["utterances"] = rows;
  doc["mean_mm"] = ev.mean_mm;
  doc["speech_mean_mm"] = ev.speech_mean_mm;
  doc["range_mm"] = {ev.min_mm, ev.max_mm};
  doc["cell_range_mm"] = {ev.cell_min_mm, ev.cell_max_mm};
  out << doc.dump(2) << '\n';
}

// Plot layout, px (the style of cli/trajectory_format.cpp).
constexpr double kPlotWidth = 960;
constexpr double kMarginLeft = 80;
constexpr double kMarginRight = 20;
constexpr double kTop = 84;  // below the title, the note's two lines, the legend and the segment labels
constexpr double kDominanceHeight = 180;
constexpr double kTrajectoryHeight = 260;
constexpr double kGap = 40;

// The paper's Fig. 3: the dominance functions of the utterance's segments for one sensor (top), and the
// synthetic (dashed) against the recorded (solid) trajectory of one axis (bottom).
void write_plot(std::ostream& out, const ema::Recording& r, const synth::Timeline& timeline, const std::vector<synth::Pose>& predicted,
                const std::vector<std::vector<double>>& dominance, int sensor, int axis, const ema::Evaluation& ev,
                const std::string& note) {
  const std::vector<synth::Pose> recorded = ema::recorded_displacement(r);
  const double t0 = r.time_s(0), t1 = r.time_s(r.frame_count() - 1);
  const double plot_w = kPlotWidth - kMarginLeft - kMarginRight;
  auto x_of = [&](double t) { return kMarginLeft + plot_w * (t - t0) / std::max(t1 - t0, 1e-3); };
  const double height = kTop + kDominanceHeight + kGap + kTrajectoryHeight + 50;
  const synth::SensorInfo& info = synth::articulatory_sensors()[static_cast<std::size_t>(sensor)];
  double dmax = 1e-9;
  for (const auto& curve : dominance)
    for (double d : curve) dmax = std::max(dmax, d);
  double lo = 0, hi = 0;
  for (std::size_t f = 0; f < r.frame_count(); ++f) {
    lo = std::min({lo, recorded[f](sensor, axis), predicted[f](sensor, axis)});
    hi = std::max({hi, recorded[f](sensor, axis), predicted[f](sensor, axis)});
  }
  if (hi - lo < 1.0) hi = lo + 1.0;
  const double dtop = kTop, ttop = kTop + kDominanceHeight + kGap;
  auto y_dom = [&](double d) { return dtop + kDominanceHeight - (kDominanceHeight - 6) * d / dmax; };
  auto y_traj = [&](double v) { return ttop + kTrajectoryHeight - 4 - (kTrajectoryHeight - 8) * (v - lo) / (hi - lo); };
  double rms = 0;
  for (const ema::UtteranceRms& u : ev.utterances)
    if (u.name == r.name) rms = u.rms_mm(sensor, axis);

  out << fmt::format(R"(<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="12">)",
                     kPlotWidth, height)
      << '\n';
  out << R"(<rect width="100%" height="100%" fill="white"/>)" << '\n';
  out << fmt::format(R"(<text x="{}" y="20" font-size="15">{} — {} ({}) {} axis, model {}: RMS {:.2f} mm</text>)", kMarginLeft,
                     xml_escape(r.name), info.role, info.label, synth::kAxisNames[axis], model_name(ev), rms)
      << '\n';
  // The note in up to two lines, broken after the last "; " that leaves the first within the width.
  constexpr std::size_t kNoteLineChars = 150;
  std::string first = note, second;
  if (note.size() > kNoteLineChars) {
    const std::size_t cut = note.rfind("; ", kNoteLineChars);
    if (cut != std::string::npos) {
      first = note.substr(0, cut + 1);
      second = note.substr(cut + 2);
    }
  }
  out << fmt::format(R"(<text x="{}" y="33" font-size="10" fill="#a00">{}</text>)", kMarginLeft, xml_escape(first)) << '\n';
  if (!second.empty())
    out << fmt::format(R"(<text x="{}" y="45" font-size="10" fill="#a00">{}</text>)", kMarginLeft, xml_escape(second)) << '\n';
  out << fmt::format(
             R"(<text x="{}" y="59">top: dominance D_p(t) of each segment for {} (eq. 2); bottom: displacement from the static frame, mm — recorded solid, synthetic dashed</text>)",
             kMarginLeft, info.label)
      << '\n';
  for (double top : {dtop, ttop}) {
    const double h = top == dtop ? kDominanceHeight : kTrajectoryHeight;
    out << fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#888"/>)", kMarginLeft, top, plot_w, h) << '\n';
  }
  for (const synth::TimedPhoneme& p : timeline.phonemes) {
    out << fmt::format(R"(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#ddd"/>)", x_of(p.start_s), dtop,
                       ttop + kTrajectoryHeight)
        << '\n';
    out << fmt::format(R"(<text x="{:.1f}" y="{}" text-anchor="middle">{}</text>)", x_of(p.key_s), dtop - 4, xml_escape(p.phoneme)) << '\n';
  }
  static constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  for (std::size_t p = 0; p < dominance.size(); ++p) {
    out << fmt::format(R"(<polyline fill="none" stroke="{}" stroke-width="1.2" points=")", kColours[p % 8]);
    for (std::size_t f = 0; f < r.frame_count(); ++f) out << fmt::format("{:.1f},{:.1f} ", x_of(r.time_s(f)), y_dom(dominance[p][f]));
    out << "\"/>\n";
  }
  out << fmt::format(R"(<text x="8" y="{:.0f}">D (max {:.2f})</text>)", dtop + 14, dmax) << '\n';
  for (int series = 0; series < 2; ++series) {
    out << fmt::format(R"(<polyline fill="none" stroke="{}" stroke-width="1.6"{} points=")", series == 0 ? "#000" : "#d62728",
                       series == 0 ? "" : R"( stroke-dasharray="6,4")");
    for (std::size_t f = 0; f < r.frame_count(); ++f) {
      const double v = series == 0 ? recorded[f](sensor, axis) : predicted[f](sensor, axis);
      out << fmt::format("{:.1f},{:.1f} ", x_of(r.time_s(f)), y_traj(v));
    }
    out << "\"/>\n";
  }
  out << fmt::format(R"(<text x="8" y="{:.0f}">{:.1f} mm</text><text x="8" y="{:.0f}">{:.1f} mm</text>)", ttop + 12, hi,
                     ttop + kTrajectoryHeight, lo)
      << '\n';
  out << fmt::format(R"(<text x="{}" y="{:.0f}">{:.3f} s</text><text x="{}" y="{:.0f}" text-anchor="end">{:.3f} s</text>)", kMarginLeft,
                     ttop + kTrajectoryHeight + 18, t0, kMarginLeft + plot_w, ttop + kTrajectoryHeight + 18, t1)
      << "\n</svg>\n";
}

// The plot is checked before the (possibly minutes-long) fit: an SVG path whose directory exists.
CommandResult check_plot_path(const std::string& plot) {
  const std::filesystem::path p(plot);
  if (p.extension() != ".svg") return std::unexpected(CommandError{kExitBadInput, "--plot: only .svg is written (got '" + plot + "')"});
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return std::unexpected(CommandError{kExitBadInput, "--plot: directory " + dir.string() + " does not exist"});
  if (std::filesystem::is_directory(p, ec)) return std::unexpected(CommandError{kExitBadInput, "--plot: " + plot + " is a directory"});
  return {};
}

CommandResult run_eval(const EvalArgs& a, std::ostream& out, std::ostream& err) {
  auto model = synth::parse_model(a.model);
  if (!model) return std::unexpected(CommandError{kExitBadInput, "--model: " + model.error()});
  if (a.protocol != "held-out" && a.protocol != "in-sample")
    return std::unexpected(CommandError{kExitBadInput, "--protocol: '" + a.protocol + "' is not one of held-out, in-sample"});
  const ema::Protocol protocol = a.protocol == "held-out" ? ema::Protocol::held_out : ema::Protocol::in_sample;
  if (*model == synth::Model::fitted && protocol == ema::Protocol::in_sample)
    return std::unexpected(CommandError{kExitBadInput, "--protocol: fitted is scored held-out only (its parameters are learned)"});
  if (a.reference != "none" && a.reference != "rest" && a.reference != "own-key-poses")
    return std::unexpected(CommandError{kExitBadInput, "--reference: '" + a.reference + "' is not one of none, rest, own-key-poses"});
  const ema::Reference reference = a.reference == "rest"            ? ema::Reference::rest
                                   : a.reference == "own-key-poses" ? ema::Reference::own_key_poses
                                                                    : ema::Reference::none;
  if (reference != ema::Reference::none && protocol == ema::Protocol::in_sample)
    return std::unexpected(CommandError{kExitBadInput, "--reference: a reference is scored held-out only"});
  if (reference == ema::Reference::own_key_poses && *model == synth::Model::fitted)
    return std::unexpected(CommandError{kExitBadInput, "--reference: own-key-poses is for paper and cm (fitted solves its own targets)"});
  if (a.split != "by-phone" && a.split != "alternate")
    return std::unexpected(CommandError{kExitBadInput, "--split: '" + a.split + "' is not one of by-phone, alternate"});
  const ema::SegmentSplit segment_split = a.split == "alternate" ? ema::SegmentSplit::alternate : ema::SegmentSplit::by_phone;
  if (a.format != "text" && a.format != "json" && a.format != "csv")
    return std::unexpected(CommandError{kExitBadInput, "--format: '" + a.format + "' is not one of text, json, csv"});
  if (a.axis != "x" && a.axis != "y" && a.axis != "z")
    return std::unexpected(CommandError{kExitBadInput, "--axis: '" + a.axis + "' is not one of x, y, z"});
  if (!(a.epsilon > 0 && a.epsilon < 1)) return std::unexpected(CommandError{kExitBadInput, "--epsilon: expected a value in (0, 1)"});
  if (!(a.c > 0)) return std::unexpected(CommandError{kExitBadInput, "--c: expected a positive exponent"});
  const auto eq1_axes = parse_eq1_axes(a.eq1_axes);
  if (!eq1_axes) return std::unexpected(eq1_axes.error());
  const auto eq1_scope = parse_eq1_scope(a.eq1_scope);
  if (!eq1_scope) return std::unexpected(eq1_scope.error());
  if (!a.plot.empty()) {
    if (auto ok = check_plot_path(a.plot); !ok) return std::unexpected(ok.error());
  }
  auto db = store::open_store(a.db);
  if (!db) return std::unexpected(CommandError{kExitFailure, db.error().message});
  auto speaker = store::load_speaker(*db, a.speaker);
  if (!speaker) return std::unexpected(CommandError{kExitBadInput, "--speaker: " + speaker.error().message});
  auto recordings = store::load_recordings(*db, a.speaker);
  if (!recordings) return std::unexpected(CommandError{kExitFailure, recordings.error().message});
  if (recordings->empty())
    return std::unexpected(CommandError{kExitBadInput, "--speaker: speaker '" + a.speaker + "' has no recordings (fayin import first)"});
  auto phone_set = store::speaker_phone_set(*db, a.speaker);
  if (!phone_set) return std::unexpected(CommandError{kExitFailure, phone_set.error().message});
  if (*model == synth::Model::fitted && reference == ema::Reference::none)
    err << "eval: fitting dominance parameters and targets by least squares ...\n";
  const synth::CoarticulationParams params{a.c, a.epsilon, *eq1_axes, *eq1_scope};
  auto ev = ema::evaluate(*recordings, *speaker, *model, params, protocol, reference, segment_split);
  if (!ev) return std::unexpected(CommandError{kExitBadInput, "speaker " + a.speaker + ": " + ev.error().message});

  if (a.format == "text")
    write_text(out, *ev, *speaker, *phone_set);
  else if (a.format == "csv")
    write_csv(out, *ev);
  else
    write_json(out, *ev, *speaker, *phone_set);

  if (a.plot.empty()) return {};
  std::size_t index = 0;
  if (!a.utterance.empty()) {
    auto it = std::ranges::find_if(*recordings, [&](const ema::Recording& r) { return r.name == a.utterance; });
    if (it == recordings->end())
      return std::unexpected(CommandError{kExitBadInput, "--utterance: no recording named '" + a.utterance + "'"});
    index = static_cast<std::size_t>(it - recordings->begin());
  }
  const ema::Recording& r = (*recordings)[index];
  int sensor = -1;
  if (!a.sensor.empty()) {
    auto s = synth::find_sensor(a.sensor);
    if (!s) return std::unexpected(CommandError{kExitBadInput, "--sensor: '" + a.sensor + "' is not a sensor role or label"});
    sensor = static_cast<int>(*s);
    if (!r.present[static_cast<std::size_t>(sensor)])
      return std::unexpected(CommandError{kExitBadInput, "--sensor: recording " + r.name + " has no " + a.sensor});
  } else {
    // The paper's Fig. 3 shows the lower lip; else the first recorded sensor.
    sensor = r.present[static_cast<std::size_t>(synth::Sensor::lower_lip)] ? static_cast<int>(synth::Sensor::lower_lip) : 0;
    while (sensor < synth::kSensorCount - 1 && !r.present[static_cast<std::size_t>(sensor)]) ++sensor;
  }
  const int axis = a.axis[0] - 'x';
  // Leave-one-recording-out builds one fold per recording: show the fold that predicted this one. The
  // 2-fold segment split predicts every recording from both folds; fold 1 is shown.
  const bool fold_per_recording = ev->folds.size() == recordings->size() && recordings->size() > 1;
  const std::size_t shown_fold = fold_per_recording ? index : 0;
  const ema::Fold* fold = ev->folds.empty() ? nullptr : &ev->folds[shown_fold];
  const synth::FittedDominance* fitted = fold != nullptr && *model == synth::Model::fitted ? &fold->fitted : nullptr;
  const auto dominance =
      ema::dominance_curves(r, ev->timelines[index], fold != nullptr ? fold->speaker : *speaker, *model, fitted, params, sensor);
  std::ofstream file(a.plot, std::ios::binary | std::ios::trunc);
  if (!file) return std::unexpected(CommandError{kExitFailure, "--plot: " + a.plot + ": cannot write"});
  write_plot(file, r, ev->timelines[index], ev->predicted_mm[index], dominance, sensor, axis, *ev,
             comparability(*phone_set) + (fold != nullptr ? fmt::format("; dominance of fold {} shown", shown_fold + 1) : ""));
  file.flush();
  if (!file) return std::unexpected(CommandError{kExitFailure, "--plot: " + a.plot + ": write failed"});
  return {};
}

}  // namespace

void add_eval_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<EvalArgs>(
      app, action, "eval", "RMS (eq. 5) of synthesis against a speaker's imported recordings (Table 1 layout)", run_eval);
  cmd->add_option("--speaker", args->speaker, "Speaker id with imported recordings")->required();
  add_model_option(cmd, args->model, "paper, cm, or fitted (learned dominance)");
  cmd->add_option("--protocol", args->protocol,
                  "held-out (per fold: targets, key fractions and fitted's dominance from the training segments only) or "
                  "in-sample (the paper's: targets and key times from every segment; not for fitted)")
      ->capture_default_str();
  cmd->add_option("--reference", args->reference,
                  "Held out, score a reference in place of the model's forecast, on the same folds and frames: rest (no movement, "
                  "what any model has to beat) or own-key-poses (paper or cm with every segment's own recorded key pose and "
                  "key time as its target: reads the held-out data on purpose, so that the error left is the blend's)")
      ->capture_default_str();
  cmd->add_option("--split", args->split,
                  "Held out with one recording, how its speech segments are dealt to the two folds: by-phone (each phone's tokens "
                  "alternate between the folds, so every phone met twice is scored) or alternate (even- and odd-numbered segments)")
      ->capture_default_str();
  cmd->add_option("--format", args->format, "Output: text, json or csv")->capture_default_str();
  cmd->add_option("--plot", args->plot, "Write the paper's Fig. 3 (dominance functions, synthetic vs recorded) as SVG");
  cmd->add_option("--utterance", args->utterance, "Recording to plot (default: the first)");
  cmd->add_option("--sensor", args->sensor, "Sensor to plot, role or label (default: lower_lip, as in the paper)");
  cmd->add_option("--axis", args->axis, "Axis to plot: x, y or z")->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon, "Dominance at a segment's start and end (eq. 3), (0, 1)")->capture_default_str();
  add_eq1_axes_option(cmd, args->eq1_axes);
  add_eq1_scope_option(cmd, args->eq1_scope);
  cmd->add_option("--c", args->c, "Dominance exponent (eq. 2), > 0")->capture_default_str();
  add_db_option(cmd, args->db);
}

}  // namespace fayin::cli
