#pragma once
// The JSON shapes of children, error records, drills, assignments, plays and the analysis (docs/records.md), as
// the records route files answer them and a child's export gathers them. No Beast.
#include <nlohmann/json.hpp>

#include <vector>

#include "records/analysis.hpp"
#include "records/records.hpp"

namespace fayin::api {

nlohmann::json child_json(const records::Child& c);
nlohmann::json record_json(const records::ErrorRecord& r);
nlohmann::json drill_json(const records::Drill& d);
// A drill not stored (a proposed one): its name, source and items, each {text, pair_with, repetitions, hanzi,
// pair_hanzi}: a body POST /drills takes as it is (given Hanzi are checked to read as their texts, then kept).
nlohmann::json new_drill_json(const records::NewDrill& d);
nlohmann::json assignment_json(const records::Assignment& a);
nlohmann::json play_json(const records::Play& p);
// A spoken attempt; assignment_id and record_id null when there is none.
nlohmann::json attempt_json(const records::SpokenAttempt& a);
// {week, attempts, errors, by_kind} a week, oldest first.
nlohmann::json weeks_json(const std::vector<records::Week>& weeks);
// {unit, weeks} a unit of the paper's §2 (an initial, a final, a tone).
nlohmann::json units_json(const std::vector<records::UnitTrend>& units);
nlohmann::json analysis_json(const records::Analysis& a);

}  // namespace fayin::api
