#include "api/records_routes.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "api/base64.hpp"
#include "api/json_fields.hpp"
#include "api/route_helpers.hpp"
#include "auth/accounts.hpp"
#include "http/json_body.hpp"
#include "records/analysis.hpp"
#include "records/records.hpp"

// Audit entries (docs/records.md "Audit"): one per object read or changed, with the object's own id: a list of
// records is one (read, record, id) per record listed, and a list of assignments likewise. The two kinds that
// stand for a collection of one child carry the child's id: analysis (the analysis, proposed drill and the
// weeks of progress) and child_code (issue_code, revoke_codes), since a child's codes have no single id and
// vanish when revoked. Drills are not a child's data: their changes are audited, their reads are not.
namespace fayin::api {
namespace {

using http::ApiRequest;
using http::ApiResponse;
using http::Respond;
using nlohmann::json;

// One place maps a records failure to HTTP (records/records.hpp).
ApiResponse records_error(const records::RecordsError& e) {
  using Kind = records::RecordsError::Kind;
  switch (e.kind) {
    case Kind::bad_input: return invalid(e.message);
    case Kind::not_found: return http::error_response(404, "not_found", e.message);
    case Kind::conflict: return http::error_response(409, "conflict", e.message);
    case Kind::failure: break;
  }
  return http::error_response(500, "store_failed", e.message);
}

ApiResponse no_content() { return ApiResponse{.status = 204, .content_type = "application/json", .body = "", .headers = {}}; }

// The media type without parameters, lower-case: "Audio/WAV; codecs=1" -> "audio/wav".
std::string media_type(std::string_view content_type) {
  content_type = content_type.substr(0, content_type.find(';'));
  while (!content_type.empty() && std::isspace(static_cast<unsigned char>(content_type.back()))) content_type.remove_suffix(1);
  while (!content_type.empty() && std::isspace(static_cast<unsigned char>(content_type.front()))) content_type.remove_prefix(1);
  std::string lower(content_type);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower;
}

bool is_wav_type(std::string_view content_type) {
  const std::string type = media_type(content_type);
  return type == "audio/wav" || type == "audio/x-wav" || type == "audio/wave";
}

// JSON shapes (docs/records.md) -----------------------------------------------------------------------------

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
  json items = json::array();
  for (const records::DrillItem& i : d.items)
    items.push_back({{"text", i.text}, {"pair_with", i.pair_with}, {"repetitions", i.repetitions}});
  return {{"id", d.id},
          {"name", d.name},
          {"source", d.source},
          {"created_by", d.created_by},
          {"created_s", d.created_s},
          {"updated_s", d.updated_s},
          {"items", std::move(items)}};
}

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

json confusion_json(const records::Confusion& c) { return {{"labels", c.labels}, {"counts", c.counts}}; }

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

std::vector<records::Attempt> attempts_of(const std::vector<records::ErrorRecord>& list) {
  std::vector<records::Attempt> out;
  out.reserve(list.size());
  for (const records::ErrorRecord& r : list) out.push_back({r.target, r.produced, r.date});
  return out;
}

// The paper's §5 practice from a child's own errors: the pairs it confuses most, compared side by side, then
// the texts it gets wrong most that no chosen pair already shows.
records::NewDrill proposed_drill(const records::Analysis& a, std::string_view child_name) {
  records::NewDrill d;
  d.name = fmt::format("Proposed from {}'s errors", child_name);
  d.source = "proposed";
  std::set<std::string> paired;
  for (const records::PairCount& p : a.confusable_pairs) {
    if (d.items.size() == static_cast<std::size_t>(kProposedPairs)) break;
    d.items.push_back({p.a, p.b, kProposedPairRepetitions});
    paired.insert(p.a);
    paired.insert(p.b);
  }
  int singles = 0;
  for (const records::TextRate& t : a.fallible_texts) {
    if (singles == kProposedTexts) break;
    if (paired.contains(t.text)) continue;
    d.items.push_back({t.text, "", kProposedTextRepetitions});
    ++singles;
  }
  return d;
}

json new_drill_json(const records::NewDrill& d) {
  json items = json::array();
  for (const records::DrillItem& i : d.items)
    items.push_back({{"text", i.text}, {"pair_with", i.pair_with}, {"repetitions", i.repetitions}});
  return {{"name", d.name}, {"source", d.source}, {"items", std::move(items)}};
}

// Bodies ----------------------------------------------------------------------------------------------------

// A body's fields (api/json_fields.hpp) and a child's hearing among them.
class Fields : public JsonFields {
 public:
  using JsonFields::JsonFields;

  std::optional<records::Hearing> hearing(std::string_view key, bool required = true) {
    const auto name = text(key, required);
    if (!name) return std::nullopt;
    const auto h = records::parse_hearing(*name);
    if (!h) fail(key, "one of none, hearing_aid, cochlear_implant, bimodal is required");
    return h;
  }
};

constexpr std::int64_t kMaxId = std::numeric_limits<std::int64_t>::max();

// POST /children. teacher_ids is read when present; whether the caller may set it is the handler's rule.
std::expected<records::NewChild, ApiResponse> new_child(const json& body) {
  Fields f(body, "", {"pseudonym", "birth_year", "hearing", "notes", "consent", "teacher_ids"});
  records::NewChild c;
  const auto pseudonym = f.text("pseudonym");
  const auto birth_year = f.integer("birth_year", records::kMinBirthYear, records::kMaxBirthYear);
  const auto hearing = f.hearing("hearing");
  const auto notes = f.text("notes", false);
  const json* consent = f.object("consent");
  const auto teachers = f.ids("teacher_ids", false);
  if (!f.ok()) return std::unexpected(f.error());
  Fields cf(*consent, "consent", {"given_by", "date"});
  const auto given_by = cf.text("given_by");
  const auto date = cf.text("date");
  if (!cf.ok()) return std::unexpected(cf.error());
  if (*given_by != "parent" && *given_by != "guardian")
    return std::unexpected(invalid("consent.given_by: 'parent' or 'guardian' is required"));
  c.pseudonym = *pseudonym;
  c.birth_year = static_cast<int>(*birth_year);
  c.hearing = *hearing;
  c.notes = notes.value_or("");
  c.consent_given_by = *given_by;
  c.consent_date = *date;
  c.teacher_ids = teachers.value_or(std::vector<std::int64_t>{});
  return c;
}

std::expected<records::ChildPatch, ApiResponse> child_patch(const json& body) {
  Fields f(body, "", {"pseudonym", "birth_year", "hearing", "notes", "teacher_ids"});
  records::ChildPatch p;
  p.pseudonym = f.text("pseudonym", false);
  if (const auto year = f.integer("birth_year", records::kMinBirthYear, records::kMaxBirthYear, false))
    p.birth_year = static_cast<int>(*year);
  p.hearing = f.hearing("hearing", false);
  p.notes = f.text("notes", false);
  p.teacher_ids = f.ids("teacher_ids", false);
  if (!f.ok()) return std::unexpected(f.error());
  if (body.empty()) return std::unexpected(invalid("body: at least one of pseudonym, birth_year, hearing, notes, teacher_ids is required"));
  return p;
}

std::expected<records::NewRecord, ApiResponse> new_record(const json& body) {
  Fields f(body, "", {"target", "produced", "date", "note"});
  const auto target = f.text("target");
  const auto produced = f.text("produced");
  const auto date = f.text("date", false);
  const auto note = f.text("note", false);
  if (!f.ok()) return std::unexpected(f.error());
  return records::NewRecord{.target = *target, .produced = *produced, .date = date.value_or(""), .note = note.value_or("")};
}

std::expected<records::NewDrill, ApiResponse> new_drill(const json& body) {
  Fields f(body, "", {"name", "source", "items"});
  const auto name = f.text("name");
  const auto source = f.text("source", false);
  const json* items = f.array("items");
  if (!f.ok()) return std::unexpected(f.error());
  if (source && *source != "hand" && *source != "library" && *source != "proposed")
    return std::unexpected(invalid("source: one of hand, library, proposed is required"));
  if (items->empty() || items->size() > records::kMaxDrillItems)
    return std::unexpected(invalid(fmt::format("items: 1-{} items are required, not {}", records::kMaxDrillItems, items->size())));
  records::NewDrill d;
  d.name = *name;
  d.source = source.value_or("hand");
  for (std::size_t i = 0; i < items->size(); ++i) {
    Fields item((*items)[i], fmt::format("items[{}]", i), {"text", "pair_with", "repetitions"});
    const auto text = item.text("text");
    const auto pair_with = item.text("pair_with", false);
    const auto repetitions = item.integer("repetitions", 1, records::kMaxRepetitions, false);
    if (!item.ok()) return std::unexpected(item.error());
    d.items.push_back({*text, pair_with.value_or(""), static_cast<int>(repetitions.value_or(1))});
  }
  return d;
}

struct NewAssignment {
  std::int64_t drill_id = 0;
  std::string due_date;
};

std::expected<NewAssignment, ApiResponse> new_assignment(const json& body) {
  Fields f(body, "", {"drill_id", "due_date"});
  const auto drill = f.integer("drill_id", 1, kMaxId);
  const auto due = f.text("due_date");
  if (!f.ok()) return std::unexpected(f.error());
  return NewAssignment{*drill, *due};
}

struct NewPlay {
  records::PlayEvent event = records::PlayEvent::play;
  int item = -1;
};

std::expected<NewPlay, ApiResponse> new_play(const json& body) {
  Fields f(body, "", {"event", "item"});
  const auto event = f.text("event");
  if (!f.ok()) return std::unexpected(f.error());
  if (*event == "complete") {
    if (f.has("item")) return std::unexpected(invalid("item: only a play names an item"));
    return NewPlay{records::PlayEvent::complete, -1};
  }
  if (*event != "play") return std::unexpected(invalid("event: 'play' or 'complete' is required"));
  const auto item = f.integer("item", 0, static_cast<std::int64_t>(records::kMaxDrillItems) - 1);
  if (!f.ok()) return std::unexpected(f.error());
  return NewPlay{records::PlayEvent::play, static_cast<int>(*item)};
}

// ?children=1,2,3: positive ids, each once, at most kMaxAnalysisChildren; nullopt when absent.
std::expected<std::optional<std::vector<std::int64_t>>, ApiResponse> children_query(const ApiRequest& req) {
  const auto it = req.query.find("children");
  if (it == req.query.end()) return std::nullopt;
  const auto bad = [] {
    return std::unexpected(http::error_response(
        400, "bad_query", fmt::format("children: 1-{} child ids (integers) separated by commas are expected", kMaxAnalysisChildren)));
  };
  std::vector<std::int64_t> ids;
  std::string_view rest = it->second;
  while (true) {
    const auto comma = rest.find(',');
    std::int64_t id = 0;
    if (!parse_integer(rest.substr(0, comma), id) || id < 1) return bad();
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    if (ids.size() > kMaxAnalysisChildren) return bad();
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return ids;
}

// The handlers ----------------------------------------------------------------------------------------------

class RecordsHandlers {
 public:
  explicit RecordsHandlers(RecordsServices s) : s_(s) {}

  // GET /children: the caller's children (an admin's: all), each read audited.
  void list_children(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto list = records::Records(db()).list_children(is_teacher(*session) ? session->user.id : 0);
    if (!list) return respond(records_error(list.error()));
    json out = json::array();
    std::vector<std::int64_t> ids;
    for (const records::Child& c : *list) {
      out.push_back(child_json(c));
      ids.push_back(c.id);
    }
    if (!audit_each(*session, req, "read", "child", ids)) return respond(audit_refused());
    respond(private_json(200, {{"children", std::move(out)}}));
  }

  // POST /children: a teacher becomes the child's teacher; only an admin names teachers.
  void create_child(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto child = new_child(*body);
    if (!child) return respond(child.error());
    if (is_teacher(*session)) {
      if (body->contains("teacher_ids")) return respond(teachers_are_admins());
      child->teacher_ids = {session->user.id};
    }
    std::lock_guard lock(mutex());
    auto made = audited(
        db(), {session->user.id, "create", "child", req.remote_address}, [](const records::Child& c) { return c.id; },
        [&] { return records::Records(db()).add_child(*child, session->user.id, now_s()); }, records_error);
    if (!made) return respond(made.error());
    ApiResponse r = private_json(201, {{"child", child_json(*made)}});
    r.headers.emplace_back("Location", fmt::format("/api/v1/children/{}", made->id));
    respond(std::move(r));
  }

  void child(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    if (!audit(db(), session->user.id, "read", "child", child->id, req.remote_address)) return respond(audit_refused());
    respond(private_json(200, {{"child", child_json(*child)}}));
  }

  void update_child(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto patch = child_patch(*body);
    if (!patch) return respond(patch.error());
    if (patch->teacher_ids && is_teacher(*session)) return respond(teachers_are_admins());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto updated = audited(
        db(), {session->user.id, "update", "child", req.remote_address}, child->id,
        [&] { return records::Records(db()).update_child(child->id, *patch); }, records_error);
    if (!updated) return respond(updated.error());
    respond(private_json(200, {{"child", child_json(*updated)}}));
  }

  // DELETE /children/{id}: the child's user and everything of it (records/records.hpp erase_child).
  void erase_child(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto erased = audited(
        db(), {session->user.id, "erase", "child", req.remote_address}, child->id,
        [&] { return records::Records(db()).erase_child(child->id); }, records_error);
    if (!erased) return respond(erased.error());
    // erase_child's own checkpoint ran inside audited()'s transaction, before the commit: the WAL is emptied
    // now, so that no copy of the erased pages stays in it (best effort, as there; retention retries hourly).
    (void)records::Records(db()).truncate_wal();
    respond(no_content());
  }

  // GET /children/{id}/export: everything stored about the child, audio as base64.
  void export_child(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    // Read (and audit) under the lock; encode (base64 of every WAV, the dump) after it, so that a large export
    // does not hold up every other request's session check.
    std::optional<records::ChildData> data;
    std::map<std::int64_t, std::string> wavs;  // record id -> WAV
    std::vector<auth::ChildCode> codes;
    {
      std::lock_guard lock(mutex());
      auto child = reachable_child(*session, req);
      if (!child) return respond(child.error());
      records::Records store(db());
      auto read = store.child_data(child->id);
      if (!read) return respond(records_error(read.error()));
      for (const records::ErrorRecord& r : read->records) {
        if (r.audio_bytes == 0) continue;
        auto wav = store.audio(child->id, r.id);
        if (!wav) return respond(records_error(wav.error()));
        wavs.emplace(r.id, std::move(*wav));
      }
      auto listed = auth::Accounts(db()).list_child_codes(child->id);
      if (!listed) return respond(auth_error(listed.error()));
      codes = std::move(*listed);
      if (!audit(db(), session->user.id, "export", "child", child->id, req.remote_address)) return respond(audit_refused());
      data = std::move(*read);
    }
    json list = json::array();
    for (const records::ErrorRecord& r : data->records) {
      json j = record_json(r);
      j["audio_s"] = r.audio_s;
      const auto wav = wavs.find(r.id);
      j["audio"] = wav == wavs.end() ? json(nullptr) : json(base64(wav->second));
      list.push_back(std::move(j));
    }
    json assignments = json::array();
    for (const records::Assignment& a : data->assignments) assignments.push_back(assignment_json(a));
    json drills = json::array();
    for (const records::Drill& d : data->drills) drills.push_back(drill_json(d));
    json plays = json::array();
    for (const records::Play& p : data->plays) plays.push_back(play_json(p));
    json code_list = json::array();
    for (const auth::ChildCode& c : codes)
      code_list.push_back({{"id", c.id}, {"issued_by", c.issued_by_user_id}, {"created_s", c.created_s}, {"expires_s", c.expires_s}});
    respond(private_json(200, {{"child", child_json(data->child)},
                               {"records", std::move(list)},
                               {"assignments", std::move(assignments)},
                               {"drills", std::move(drills)},
                               {"plays", std::move(plays)},
                               {"child_codes", std::move(code_list)}}));
  }

  // POST /children/{id}/codes: a code for the child's devices, shown in this answer only.
  void issue_code(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto code = audited(
        db(), {session->user.id, "issue_code", "child_code", req.remote_address}, child->id,
        [&] { return auth::Accounts(db()).issue_child_code(child->id, session->user.id, now_s()); }, auth_error);
    if (!code) return respond(code.error());
    respond(private_json(201, {{"code", code->code}, {"expires_s", code->info.expires_s}}));
  }

  // DELETE /children/{id}/codes: every code goes and every device of the child signs out.
  void revoke_codes(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto revoked = audited(
        db(), {session->user.id, "revoke_codes", "child_code", req.remote_address}, child->id,
        [&] { return auth::Accounts(db()).revoke_child_codes(child->id); }, auth_error);
    if (!revoked) return respond(revoked.error());
    respond(private_json(200, {{"revoked", *revoked}}));
  }

  void list_records(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto list = records::Records(db()).list_records(child->id);
    if (!list) return respond(records_error(list.error()));
    json out = json::array();
    std::vector<std::int64_t> ids;
    for (const records::ErrorRecord& r : *list) {
      out.push_back(record_json(r));
      ids.push_back(r.id);
    }
    // An empty list is a look at the child too.
    const bool audited = ids.empty() ? audit(db(), session->user.id, "read", "child", child->id, req.remote_address)
                                     : audit_each(*session, req, "read", "record", ids);
    if (!audited) return respond(audit_refused());
    respond(private_json(200, {{"records", std::move(out)}}));
  }

  void add_record(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto record = new_record(*body);
    if (!record) return respond(record.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto made = audited(
        db(), {session->user.id, "create", "record", req.remote_address}, [](const records::ErrorRecord& r) { return r.id; },
        [&] { return records::Records(db()).add_record(child->id, *record, session->user.id, now_s()); }, records_error);
    if (!made) return respond(made.error());
    respond(private_json(201, {{"record", record_json(*made)}}));
  }

  void delete_record(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto id = path_id(req, "record", "record");
    if (!id) return respond(id.error());
    auto done = audited(
        db(), {session->user.id, "delete", "record", req.remote_address}, *id,
        [&] { return records::Records(db()).delete_record(child->id, *id); },
        [&](const records::RecordsError& e) { return not_found_as(e, "record", *id); });
    if (!done) return respond(done.error());
    (void)records::Records(db()).truncate_wal();  // after the commit, as for an erase
    respond(no_content());
  }

  // PUT .../audio: the attempt's WAV as the body (not JSON): 415 for another type, 413 over the limit, 422
  // for bytes that are not a WAV the clinic can play, then 404 for a record that is not the child's.
  void put_audio(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto id = path_id(req, "record", "record");
    if (!id) return respond(id.error());
    if (!is_wav_type(req.content_type))
      return respond(http::error_response(
          415, "unsupported_media_type",
          fmt::format("audio: send the WAV as Content-Type audio/wav, not '{}'", std::string_view(req.content_type).substr(0, 64))));
    if (req.body.size() > records::kMaxAudioBytes)
      return respond(http::error_response(413, "audio_too_large",
                                          fmt::format("audio: {} bytes; at most {} are kept", req.body.size(), records::kMaxAudioBytes)));
    if (auto wav = records::check_wav(req.body); !wav) return respond(records_error(wav.error()));
    auto updated = audited(
        db(), {session->user.id, "update", "audio", req.remote_address}, *id,
        [&] { return records::Records(db()).set_audio(child->id, *id, req.body, now_s()); },
        [&](const records::RecordsError& e) { return not_found_as(e, "record", *id); });
    if (!updated) return respond(updated.error());
    respond(private_json(200, {{"record", record_json(*updated)}}));
  }

  void get_audio(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto id = path_id(req, "record", "record");
    if (!id) return respond(id.error());
    auto wav = records::Records(db()).audio(child->id, *id);
    if (!wav) return respond(not_found_as(wav.error(), "audio of record", *id));
    if (!audit(db(), session->user.id, "read", "audio", *id, req.remote_address)) return respond(audit_refused());
    respond(ApiResponse{.status = 200, .content_type = "audio/wav", .body = std::move(*wav), .headers = {}});
  }

  void child_analysis(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto attempts = child_attempts(*session, req);
    if (!attempts) return respond(attempts.error());
    respond(private_json(200, analysis_json(records::analyse(attempts->second))));
  }

  // GET /analysis?children=1,2: the caller's children as one group (an admin's: all children).
  void group_analysis(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto wanted = children_query(req);
    if (!wanted) return respond(wanted.error());
    std::vector<records::Attempt> attempts;
    std::vector<std::int64_t> ids;
    {
      std::lock_guard lock(mutex());
      records::Records store(db());
      if (*wanted) {
        for (std::int64_t id : **wanted) {
          auto child = reachable_child_id(*session, id);
          if (!child) return respond(child.error());
          ids.push_back(id);
        }
      } else {
        auto list = store.list_children(is_teacher(*session) ? session->user.id : 0);
        if (!list) return respond(records_error(list.error()));
        for (const records::Child& c : *list) ids.push_back(c.id);
      }
      for (std::int64_t id : ids) {
        auto list = store.list_records(id);
        if (!list) return respond(records_error(list.error()));
        for (records::Attempt& a : attempts_of(*list)) attempts.push_back(std::move(a));
      }
      if (!audit_each(*session, req, "read", "analysis", ids)) return respond(audit_refused());
    }
    json out = analysis_json(records::analyse(attempts));
    out["children"] = ids;
    respond(private_json(200, out));
  }

  // GET /children/{id}/proposed-drill: not stored; POST it to /drills to keep it. 422 no_errors for a child
  // without an error recorded, since there is nothing to practise from.
  void proposed(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto attempts = child_attempts(*session, req);
    if (!attempts) return respond(attempts.error());
    const records::Analysis analysis = records::analyse(attempts->second);
    if (analysis.errors == 0)
      return respond(http::error_response(
          422, "no_errors",
          fmt::format("child {}: no error recorded in {} attempts; nothing to propose", attempts->first.id, analysis.attempts)));
    respond(private_json(200, {{"drill", new_drill_json(proposed_drill(analysis, attempts->first.login_name))}}));
  }

  void list_assignments(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto list = assignments_json(*session, req, child->id, false);
    if (!list) return respond(list.error());
    respond(private_json(200, {{"assignments", std::move(*list)}}));
  }

  void assign(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto wanted = new_assignment(*body);
    if (!wanted) return respond(wanted.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    // A drill the caller may not reach is a bad value of the body, not a missing path.
    if (auto drill = reachable_drill_id(*session, wanted->drill_id); !drill) {
      if (drill.error().status != 404) return respond(drill.error());
      return respond(invalid(fmt::format("drill_id: no drill {}{}", wanted->drill_id, is_teacher(*session) ? " of yours" : "")));
    }
    auto made = audited(
        db(), {session->user.id, "create", "assignment", req.remote_address}, [](const records::Assignment& a) { return a.id; },
        [&] { return records::Records(db()).assign(child->id, wanted->drill_id, wanted->due_date, session->user.id, now_s()); },
        records_error);
    if (!made) return respond(made.error());
    respond(private_json(201, {{"assignment", assignment_json(*made)}}));
  }

  void unassign(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto child = reachable_child(*session, req);
    if (!child) return respond(child.error());
    auto id = path_id(req, "assignment", "assignment");
    if (!id) return respond(id.error());
    auto done = audited(
        db(), {session->user.id, "delete", "assignment", req.remote_address}, *id,
        [&] { return records::Records(db()).delete_assignment(child->id, *id); },
        [&](const records::RecordsError& e) { return not_found_as(e, "assignment", *id); });
    if (!done) return respond(done.error());
    respond(no_content());
  }

  // GET /children/{id}/progress: the assignments with their plays, and the weekly error trend.
  void progress(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto attempts = child_attempts(*session, req);
    if (!attempts) return respond(attempts.error());
    json assignments;
    {
      std::lock_guard lock(mutex());
      // Asked again under this lock: the teacher may have been taken off the child since the first.
      if (auto child = reachable_child(*session, req); !child) return respond(child.error());
      auto list = assignments_json(*session, req, attempts->first.id, false);
      if (!list) return respond(list.error());
      assignments = std::move(*list);
    }
    const records::Analysis analysis = records::analyse(attempts->second);
    respond(private_json(
        200, {{"assignments", std::move(assignments)}, {"weeks", weeks_json(analysis.weeks)}, {"units", units_json(analysis.units)}}));
  }

  void list_drills(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto list = records::Records(db()).list_drills(is_teacher(*session) ? session->user.id : 0);
    if (!list) return respond(records_error(list.error()));
    json out = json::array();
    for (const records::Drill& d : *list) out.push_back(drill_json(d));
    respond(private_json(200, {{"drills", std::move(out)}}));
  }

  void create_drill(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto drill = new_drill(*body);
    if (!drill) return respond(drill.error());
    std::lock_guard lock(mutex());
    auto made = audited(
        db(), {session->user.id, "create", "drill", req.remote_address}, [](const records::Drill& d) { return d.id; },
        [&] { return records::Records(db()).add_drill(*drill, session->user.id, now_s()); }, records_error);
    if (!made) return respond(made.error());
    ApiResponse r = private_json(201, {{"drill", drill_json(*made)}});
    r.headers.emplace_back("Location", fmt::format("/api/v1/drills/{}", made->id));
    respond(std::move(r));
  }

  void drill(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto drill = reachable_drill(*session, req);
    if (!drill) return respond(drill.error());
    respond(private_json(200, {{"drill", drill_json(*drill)}}));
  }

  void replace_drill(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto replacement = new_drill(*body);
    if (!replacement) return respond(replacement.error());
    std::lock_guard lock(mutex());
    auto drill = reachable_drill(*session, req);
    if (!drill) return respond(drill.error());
    auto updated = audited(
        db(), {session->user.id, "update", "drill", req.remote_address}, drill->id,
        [&] { return records::Records(db()).replace_drill(drill->id, *replacement, now_s()); }, records_error);
    if (!updated) return respond(updated.error());
    respond(private_json(200, {{"drill", drill_json(*updated)}}));
  }

  // DELETE /drills/{id}: 409 while an assignment names it.
  void delete_drill(const ApiRequest& req, Respond respond) {
    auto session = staff(req);
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto drill = reachable_drill(*session, req);
    if (!drill) return respond(drill.error());
    auto done = audited(
        db(), {session->user.id, "delete", "drill", req.remote_address}, drill->id,
        [&] { return records::Records(db()).delete_drill(drill->id); }, records_error);
    if (!done) return respond(done.error());
    respond(no_content());
  }

  // GET /me/assignments: the signed-in child's own, not completed first, each with its drill.
  void my_assignments(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_.auth, req, {auth::Role::child});
    if (!session) return respond(session.error());
    std::lock_guard lock(mutex());
    auto list = assignments_json(*session, req, session->user.id, true);
    if (!list) return respond(list.error());
    respond(private_json(200, {{"assignments", std::move(*list)}}));
  }

  // POST /me/assignments/{id}/plays: the child's player logs a play of an item or the drill's completion.
  void play(const ApiRequest& req, Respond respond) {
    auto session = authorize(s_.auth, req, {auth::Role::child});
    if (!session) return respond(session.error());
    auto body = http::parse_json_body(req);
    if (!body) return respond(body.error());
    auto play = new_play(*body);
    if (!play) return respond(play.error());
    std::lock_guard lock(mutex());
    auto id = path_id(req, "id", "assignment");
    if (!id) return respond(id.error());
    records::Records store(db());
    const std::int64_t child_id = session->user.id;
    auto before = store.assignment(child_id, *id);
    if (!before) return respond(not_found_as(before.error(), "assignment", *id));
    if (play->event == records::PlayEvent::play && play->item >= before->item_count)
      return respond(invalid(fmt::format("item: {} is not 0-{} (the drill's items)", play->item, before->item_count - 1)));
    auto logged = audited(
        db(), {child_id, play->event == records::PlayEvent::play ? "play" : "complete", "assignment", req.remote_address}, *id,
        [&] { return store.log_play(child_id, *id, play->event, play->item, now_s()); }, records_error);
    if (!logged) return respond(logged.error());
    auto after = store.assignment(child_id, *id);
    if (!after) return respond(records_error(after.error()));
    respond(private_json(201, {{"play", play_json(*logged)}, {"assignment", assignment_json(*after)}}));
  }

 private:
  store::Database& db() { return s_.auth.db; }
  std::mutex& mutex() { return s_.auth.db_mutex; }

  std::expected<auth::Session, ApiResponse> staff(const ApiRequest& req) {
    return authorize(s_.auth, req, {auth::Role::admin, auth::Role::teacher});
  }

  static bool is_teacher(const auth::Session& s) { return s.user.role == auth::Role::teacher; }

  static ApiResponse teachers_are_admins() {
    return http::error_response(403, "forbidden", "teacher_ids: only an admin sets a child's teachers");
  }

  // A not_found of the store as the same 404 an unreachable id gets; other failures as they are.
  static ApiResponse not_found_as(const records::RecordsError& e, std::string_view what, std::int64_t id) {
    return api::not_found_as(e, what, id, records_error);
  }

  // With the lock held: the child when the session may reach it (an admin: any; a teacher: their own), else
  // the same 404 as for an id that does not exist.
  std::expected<records::Child, ApiResponse> reachable_child_id(const auth::Session& session, std::int64_t id) {
    records::Records store(db());
    if (is_teacher(session)) {
      auto mine = store.is_teacher_of(session.user.id, id);
      if (!mine) return std::unexpected(not_found_as(mine.error(), "child", id));
      if (!*mine) return std::unexpected(no_such("child", id));
    }
    auto child = store.child(id);
    if (!child) return std::unexpected(not_found_as(child.error(), "child", id));
    return std::move(*child);
  }

  std::expected<records::Child, ApiResponse> reachable_child(const auth::Session& session, const ApiRequest& req) {
    auto id = path_id(req, "id", "child");
    if (!id) return std::unexpected(id.error());
    return reachable_child_id(session, *id);
  }

  // With the lock held: the drill when the session may reach it (an admin: any; a teacher: their own).
  std::expected<records::Drill, ApiResponse> reachable_drill_id(const auth::Session& session, std::int64_t id) {
    auto drill = records::Records(db()).drill(id);
    if (!drill) return std::unexpected(not_found_as(drill.error(), "drill", id));
    if (is_teacher(session) && drill->created_by != session.user.id) return std::unexpected(no_such("drill", id));
    return std::move(*drill);
  }

  std::expected<records::Drill, ApiResponse> reachable_drill(const auth::Session& session, const ApiRequest& req) {
    auto id = path_id(req, "id", "drill");
    if (!id) return std::unexpected(id.error());
    return reachable_drill_id(session, *id);
  }

  // The reachable child of the path and its attempts, the analysis read audited; the lock is released on
  // return so that the analysis runs without it.
  std::expected<std::pair<records::Child, std::vector<records::Attempt>>, ApiResponse> child_attempts(const auth::Session& session,
                                                                                                      const ApiRequest& req) {
    std::lock_guard lock(mutex());
    auto child = reachable_child(session, req);
    if (!child) return std::unexpected(child.error());
    auto list = records::Records(db()).list_records(child->id);
    if (!list) return std::unexpected(records_error(list.error()));
    if (!audit(db(), session.user.id, "read", "analysis", child->id, req.remote_address)) return std::unexpected(audit_refused());
    return std::pair{std::move(*child), attempts_of(*list)};
  }

  // With the lock held: a child's assignments as JSON, each read audited; with_drill for the child's own
  // player, which also lists the ones not completed first.
  std::expected<json, ApiResponse> assignments_json(const auth::Session& session, const ApiRequest& req, std::int64_t child_id,
                                                    bool with_drill) {
    records::Records store(db());
    auto list = store.list_assignments(child_id);
    if (!list) return std::unexpected(records_error(list.error()));
    if (with_drill) std::stable_partition(list->begin(), list->end(), [](const records::Assignment& a) { return a.completed_s == 0; });
    json out = json::array();
    std::vector<std::int64_t> ids;
    for (const records::Assignment& a : *list) {
      json j = assignment_json(a);
      if (with_drill) {
        auto drill = store.drill(a.drill_id);
        if (!drill) return std::unexpected(records_error(drill.error()));
        j["drill"] = drill_json(*drill);
      }
      out.push_back(std::move(j));
      ids.push_back(a.id);
    }
    const bool audited = ids.empty() ? audit(db(), session.user.id, "read", "child", child_id, req.remote_address)
                                     : audit_each(session, req, "read", "assignment", ids);
    if (!audited) return std::unexpected(audit_refused());
    return out;
  }

  // With the lock held: one entry per id, in one transaction (one sync of the log, not one per entry).
  // Whether every entry was written (none: true).
  bool audit_each(const auth::Session& session, const ApiRequest& req, std::string_view action, std::string_view kind,
                  const std::vector<std::int64_t>& ids) {
    bool all = true;
    const auto append_all = [&] {
      for (std::int64_t id : ids) all = audit(db(), session.user.id, action, kind, id, req.remote_address) && all;
    };
    if (ids.size() <= 1) {
      append_all();
      return all;
    }
    auto done = db().transaction([&]() -> std::expected<void, store::StoreError> {
      append_all();
      if (!all) return std::unexpected(store::StoreError{"an audit entry could not be written"});
      return {};
    });
    if (!done)
      spdlog::error("event=audit_failed action={} object_kind={} count={} error=\"{}\"", action, kind, ids.size(), done.error().message);
    return done.has_value();
  }

  RecordsServices s_;
};

}  // namespace

void add_records_routes(http::Router& router, RecordsServices services) {
  auto h = std::make_shared<RecordsHandlers>(services);
  // Every answer about children, errors included, is kept out of caches.
  const auto bind = [h](void (RecordsHandlers::*fn)(const ApiRequest&, Respond)) {
    return [h, fn](const ApiRequest& r, Respond respond) { ((*h).*fn)(r, no_store(std::move(respond))); };
  };
  using H = RecordsHandlers;
  router.add("GET", "/api/v1/children", "List the caller's children", bind(&H::list_children));
  router.add("POST", "/api/v1/children", "Add a child (with consent)", bind(&H::create_child));
  router.add("GET", "/api/v1/children/{id}", "One child", bind(&H::child));
  router.add("PATCH", "/api/v1/children/{id}", "Change a child's pseudonym, birth year, hearing, notes or teachers",
             bind(&H::update_child));
  router.add("DELETE", "/api/v1/children/{id}", "Erase a child and everything stored about it", bind(&H::erase_child));
  router.add("GET", "/api/v1/children/{id}/export", "Everything stored about a child, as one JSON document", bind(&H::export_child));
  router.add("POST", "/api/v1/children/{id}/codes", "Issue a child code for the child's devices", bind(&H::issue_code));
  router.add("DELETE", "/api/v1/children/{id}/codes", "Revoke a child's codes and sign its devices out", bind(&H::revoke_codes));
  router.add("GET", "/api/v1/children/{id}/records", "A child's error records", bind(&H::list_records));
  router.add("POST", "/api/v1/children/{id}/records", "Record an attempt of a child", bind(&H::add_record));
  router.add("DELETE", "/api/v1/children/{id}/records/{record}", "Delete an error record", bind(&H::delete_record));
  router.add("PUT", "/api/v1/children/{id}/records/{record}/audio", "Store an attempt's audio (WAV)", bind(&H::put_audio));
  router.add("GET", "/api/v1/children/{id}/records/{record}/audio", "An attempt's audio (WAV)", bind(&H::get_audio));
  router.add("GET", "/api/v1/children/{id}/analysis", "The analysis of a child's error records", bind(&H::child_analysis));
  router.add("GET", "/api/v1/analysis", "The analysis of a group of the caller's children", bind(&H::group_analysis));
  router.add("GET", "/api/v1/children/{id}/proposed-drill", "A drill proposed from a child's confusable pairs and fallible texts",
             bind(&H::proposed));
  router.add("GET", "/api/v1/children/{id}/assignments", "A child's assignments", bind(&H::list_assignments));
  router.add("POST", "/api/v1/children/{id}/assignments", "Assign a drill to a child", bind(&H::assign));
  router.add("DELETE", "/api/v1/children/{id}/assignments/{assignment}", "Withdraw an assignment", bind(&H::unassign));
  router.add("GET", "/api/v1/children/{id}/progress", "A child's assignments, plays and weekly error trend", bind(&H::progress));
  router.add("GET", "/api/v1/drills", "List drills (an admin's: all; a teacher's: their own)", bind(&H::list_drills));
  router.add("POST", "/api/v1/drills", "Create a drill", bind(&H::create_drill));
  router.add("GET", "/api/v1/drills/{id}", "One drill", bind(&H::drill));
  router.add("PUT", "/api/v1/drills/{id}", "Replace a drill", bind(&H::replace_drill));
  router.add("DELETE", "/api/v1/drills/{id}", "Delete a drill that is not assigned", bind(&H::delete_drill));
  router.add("GET", "/api/v1/me/assignments", "The signed-in child's assignments with their drills", bind(&H::my_assignments));
  router.add("POST", "/api/v1/me/assignments/{id}/plays", "The signed-in child's player logs a play or the completion", bind(&H::play));
}

}  // namespace fayin::api
