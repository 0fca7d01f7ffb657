#include "api/records_json.hpp"

#include "api/to_json.hpp"

// What the API shows of the records, as they are but for the names of the two enums, a record's has_audio and
// the analysis's three confusion matrices, which it groups under "confusion".
namespace fayin::records {

inline void to_json(nlohmann::json& j, Hearing h) { j = to_string(h); }
inline void to_json(nlohmann::json& j, PlayEvent e) { j = e == PlayEvent::play ? "play" : "complete"; }

FAYIN_TO_JSON(Consent, given_by, date, recorded_by, recorded_s)
FAYIN_TO_JSON(Child, id, login_name, pseudonym, birth_year, hearing, notes, consent, teacher_ids, disabled, created_s)
FAYIN_TO_JSON(ErrorRecord, id, child_id, target, produced, target_hanzi, produced_hanzi, kinds, date, note, recorded_by, created_s,
              audio_bytes)
FAYIN_TO_JSON(DrillItem, text, pair_with, repetitions, hanzi, pair_hanzi)
FAYIN_TO_JSON(Drill, id, name, source, created_by, created_s, updated_s, items)
FAYIN_TO_JSON(Assignment, id, child_id, drill_id, drill_name, due_date, assigned_by, assigned_s, completed_s, plays, items_played,
              item_count)
FAYIN_TO_JSON(Play, id, assignment_id, item, event, at_s)
FAYIN_TO_JSON(Confusion, labels, counts)
FAYIN_TO_JSON(TextRate, text, hanzi, attempts, errors, rate)
FAYIN_TO_JSON(PairCount, a, b, a_hanzi, b_hanzi, a_heard_as_b, b_heard_as_a, count)
FAYIN_TO_JSON(Week, week, attempts, errors, by_kind)
FAYIN_TO_JSON(UnitTrend, unit, weeks)

}  // namespace fayin::records

namespace fayin::api {

using nlohmann::json;

json child_json(const records::Child& c) { return c; }

json record_json(const records::ErrorRecord& r) {
  json out = r;
  out["has_audio"] = r.audio_bytes > 0;
  return out;
}

json drill_json(const records::Drill& d) { return d; }

json new_drill_json(const records::NewDrill& d) {
  json items = json::array();
  for (const records::DrillItem& i : d.items)
    items.push_back(
        {{"text", i.text}, {"pair_with", i.pair_with}, {"repetitions", i.repetitions}, {"hanzi", i.hanzi}, {"pair_hanzi", i.pair_hanzi}});
  return {{"name", d.name}, {"source", d.source}, {"items", std::move(items)}};
}

json assignment_json(const records::Assignment& a) { return a; }

json play_json(const records::Play& p) { return p; }

json attempt_json(const records::SpokenAttempt& a) {
  const auto id_or_null = [](std::int64_t id) { return id == 0 ? json(nullptr) : json(id); };
  return {{"id", a.id},
          {"child_id", a.child_id},
          {"assignment_id", id_or_null(a.assignment_id)},
          {"item", a.item},
          {"text", a.text},
          {"hanzi", a.hanzi},
          {"bytes", a.bytes},
          {"duration_ms", a.duration_ms},
          {"created_s", a.created_s},
          {"record_id", id_or_null(a.record_id)}};
}

json weeks_json(const std::vector<records::Week>& weeks) { return weeks; }

json units_json(const std::vector<records::UnitTrend>& units) { return units; }

json analysis_json(const records::Analysis& a) {
  return {{"attempts", a.attempts},
          {"errors", a.errors},
          {"confusion", {{"initials", a.initials}, {"finals", a.finals}, {"tones", a.tones}}},
          {"fallible_texts", a.fallible_texts},
          {"confusable_pairs", a.confusable_pairs},
          {"weeks", a.weeks},
          {"units", a.units}};
}

}  // namespace fayin::api
