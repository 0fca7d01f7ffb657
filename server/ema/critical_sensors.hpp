#pragma once
// The critical sensors of an imported phone set (data/phone_sets/<phone_set>.tsv, compiled in): which sensors
// each phone holds, as the cm dominance they give (1 critical, kImportedNonCriticalDominance the others).
// data/phone_sets/README.md says where the rows come from.
#include <expected>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "synth/sensors.hpp"

namespace fayin::ema {

// An imported phone's dominance on the sensors its place does not use. Chosen leave one speaker out on the two
// recordings with a table (docs/ema.md, "Critical sensors"): of 0.1, 0.2, 0.35, 0.5 and 0.7, the value that gave the
// other speaker's `fitted` the lowest RMS held out by phone, 0.2 for each (F01 chose fsew0's, fsew0 F01's). The
// default speaker's estimated targets keep synth::kNonCriticalDominance (0.35), set before any recording was scored.
inline constexpr double kImportedNonCriticalDominance = 0.2;

// Per phone (the table's spelling), its cm dominance per sensor.
using CriticalTable = std::map<std::string, synth::PerSensor, std::less<>>;

// Parses a table: '#' comments, a header `phone ipa place critical`, one row per phone; the critical field is
// synth::parse_critical's. Errors name the line: "mocha.tsv: line 9: critical sensor 'tongue' is unknown".
std::expected<CriticalTable, std::string> parse_critical_table(std::string_view tsv, std::string_view file_name);

// The compiled-in table of a phone set ("arpabet" from arpabet.tsv, "mocha"); null for a set without one.
const CriticalTable* critical_table(std::string_view phone_set);

// A label's row: a trailing stress digit is ignored (ARPAbet's AH0 is AH's).
std::optional<synth::PerSensor> critical_dominance(const CriticalTable& table, std::string_view label);

}  // namespace fayin::ema
