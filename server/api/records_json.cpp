#include "api/records_json.hpp"

namespace fayin::api {

using nlohmann::json;

namespace {

json items_json(const std::vector<records::DrillItem>& items) {
  json out = json::array();
  for (const records::DrillItem& i : items) out.push_back({{"text", i.text}, {"pair_with", i.pair_with}, {"repetitions", i.repetitions}});
  return out;
}

json confusion_json(const records::Confusion& c) { return {{"labels", c.labels}, {"counts", c.counts}}; }

}  // namespace

json child_json(const records::Child& c) {
  return {{"id", c.id},
          {"login_name", c.login_name},
          {"pseudonym", c.pseudonym},
          {"birth_year", c.birth_year},
          {"hearing", records::to_string(c.hearing)},
          {"notes", c.notes},
          {"consent",
           {{"given_by", c.consent.given_by},
            {"date", c.consent.date},
            {"recorded_by", c.consent.recorded_by},
            {"recorded_s", c.consent.recorded_s}}},
          {"teacher_ids", c.teacher_ids},
          {"disabled", c.disabled},
          {"created_s", c.created_s}};
}

json record_json(const records::ErrorRecord& r) {
  return {{"id", r.id},
          {"child_id", r.child_id},
          {"target", r.target},
          {"produced", r.produced},
          {"kinds", r.kinds},
          {"date", r.date},
          {"note", r.note},
          {"recorded_by", r.recorded_by},
          {"created_s", r.created_s},
          {"has_audio", r.audio_bytes > 0},
          {"audio_bytes", r.audio_bytes}};
}

json drill_json(const records::Drill& d) {
  return {{"id", d.id},
          {"name", d.name},
          {"source", d.source},
          {"created_by", d.created_by},
          {"created_s", d.created_s},
          {"updated_s", d.updated_s},
          {"items", items_json(d.items)}};
}

json new_drill_json(const records::NewDrill& d) { return {{"name", d.name}, {"source", d.source}, {"items", items_json(d.items)}}; }

json assignment_json(const records::Assignment& a) {
  return {{"id", a.id},
          {"child_id", a.child_id},
          {"drill_id", a.drill_id},
          {"drill_name", a.drill_name},
          {"due_date", a.due_date},
          {"assigned_by", a.assigned_by},
          {"assigned_s", a.assigned_s},
          {"completed_s", a.completed_s},
          {"plays", a.plays},
          {"items_played", a.items_played},
          {"item_count", a.item_count}};
}

json play_json(const records::Play& p) {
  return {{"id", p.id},
          {"assignment_id", p.assignment_id},
          {"item", p.item},
          {"event", p.event == records::PlayEvent::play ? "play" : "complete"},
          {"at_s", p.at_s}};
}

json weeks_json(const std::vector<records::Week>& weeks) {
  json out = json::array();
  for (const records::Week& w : weeks)
    out.push_back({{"week", w.week}, {"attempts", w.attempts}, {"errors", w.errors}, {"by_kind", json(w.by_kind)}});
  return out;
}

json units_json(const std::vector<records::UnitTrend>& units) {
  json out = json::array();
  for (const records::UnitTrend& u : units) out.push_back({{"unit", u.unit}, {"weeks", weeks_json(u.weeks)}});
  return out;
}

json analysis_json(const records::Analysis& a) {
  json texts = json::array();
  for (const records::TextRate& t : a.fallible_texts)
    texts.push_back({{"text", t.text}, {"attempts", t.attempts}, {"errors", t.errors}, {"rate", t.rate}});
  json pairs = json::array();
  for (const records::PairCount& p : a.confusable_pairs)
    pairs.push_back({{"a", p.a}, {"b", p.b}, {"a_heard_as_b", p.a_heard_as_b}, {"b_heard_as_a", p.b_heard_as_a}, {"count", p.count}});
  return {
      {"attempts", a.attempts},
      {"errors", a.errors},
      {"confusion", {{"initials", confusion_json(a.initials)}, {"finals", confusion_json(a.finals)}, {"tones", confusion_json(a.tones)}}},
      {"fallible_texts", std::move(texts)},
      {"confusable_pairs", std::move(pairs)},
      {"weeks", weeks_json(a.weeks)},
      {"units", units_json(a.units)}};
}

}  // namespace fayin::api
