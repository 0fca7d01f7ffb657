#pragma once
// Reads a speaker's target table (data/default_speaker/targets.tsv's format): tab-separated, '#' comments,
// a header row naming `phoneme ipa <role>.<axis> ... critical`, one `rest` row of absolute positions and
// one row per phoneme of displacements, all in mm.
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "synth/speaker.hpp"

namespace fayin::synth {

// The cm dominance of a sensor that is not critical for a phoneme.
inline constexpr double kNonCriticalDominance = 0.35;

// Parses the table into speaker.rest_mm and speaker.targets (provenance estimate). Errors name the line and
// what was expected: "targets.tsv: line 12: expected 24 fields, found 23".
std::expected<Speaker, std::string> parse_speaker_table(std::string_view tsv, std::string_view file_name);

// The fields of a table's line (or the lines of a table): split at every sep, so that two seps in a row give an
// empty field and a line without one is one field. The other tables of data/default_speaker (jaw.tsv) read so too.
std::vector<std::string_view> split_table_fields(std::string_view line, char sep);

// Walks a table's lines: '\r' at a line's end is dropped, empty lines and '#' comments are skipped, the first other
// line goes to header(fields, where) and each later one to row(fields, where), fields split at tabs and where the
// "file: line N: " an error message starts with. Returns the first error either gives, or "file: no header row".
template <class Header, class Row>
std::expected<void, std::string> for_each_table_line(std::string_view tsv, std::string_view file_name, Header&& header, Row&& row) {
  bool header_seen = false;
  int line_number = 0;
  for (std::string_view line : split_table_fields(tsv, '\n')) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = std::string(file_name) + ": line " + std::to_string(line_number) + ": ";
    const std::vector<std::string_view> fields = split_table_fields(line, '\t');
    std::expected<void, std::string> ok = header_seen ? row(fields, where) : header(fields, where);
    if (!ok) return ok;
    header_seen = true;
  }
  if (!header_seen) return std::unexpected(std::string(file_name) + ": no header row");
  return {};
}

// A `critical` field's cm dominance: 1 for the sensors it names (roles or labels, comma-separated; "lip_corners"
// names both corners), `non_critical` for the others; "-" names none. Else "critical sensor 'x' is unknown".
std::expected<PerSensor, std::string> parse_critical(std::string_view field, double non_critical = kNonCriticalDominance);

// A table's number: the whole field, finite; else "'x' is not a number".
std::expected<double, std::string> parse_table_number(std::string_view field);

}  // namespace fayin::synth
