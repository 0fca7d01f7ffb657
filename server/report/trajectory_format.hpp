#pragma once
// Writes an utterance's trajectories as CSV, JSON or an SVG plot. Positions are absolute (rest +
// synthesized displacement), in mm in the head frame, rounded to 1 µm. Every format says which speaker
// produced it and, for an estimated speaker, that its targets are estimates.
#include <expected>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "pipeline/utterance.hpp"
#include "synth/speaker.hpp"

namespace fayin::report {

enum class TrajectoryFormat { csv, json, svg };

std::expected<TrajectoryFormat, std::string> parse_trajectory_format(std::string_view name);

struct TrajectoryReport {
  const pipeline::Utterance& utterance;
  const synth::Speaker& speaker;
  std::string_view text;
  synth::Model model;
};

void write_csv(std::ostream& out, const TrajectoryReport& report);
void write_json(std::ostream& out, const TrajectoryReport& report);
// A plot: one panel per sensor, x/y/z displacement from rest over time, phoneme segments marked.
void write_svg(std::ostream& out, const TrajectoryReport& report);

// The syllables of a text as the JSON report shows them, and the API's texts and clips too: source, column,
// pinyin, initial, final, tone and phonemes of each.
nlohmann::json syllables_json(const std::vector<text::Syllable>& syllables);

// The provenance line every report carries, e.g. "speaker default: targets are ENGINEERING ESTIMATES, not
// measurements".
std::string provenance_note(const synth::Speaker& speaker);

}  // namespace fayin::report
