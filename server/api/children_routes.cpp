// Children under /api/v1/children (docs/records.md): the caller's children, adding one (with consent), reading,
// changing and erasing one, everything stored about one as a single document, and the codes of its devices.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "api/base64.hpp"
#include "api/json_fields.hpp"
#include "api/records_handlers.hpp"
#include "api/records_json.hpp"
#include "auth/accounts.hpp"
#include "auth/audit.hpp"
#include "http/json_body.hpp"

namespace fayin::api {
namespace {

using nlohmann::json;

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

ApiResponse teachers_are_admins() { return http::error_response(403, "forbidden", "teacher_ids: only an admin sets a child's teachers"); }

// What GET /children/{id}/export shows, read under the lock and encoded after it.
struct ChildExport {
  records::ChildData data;
  std::map<std::int64_t, std::string> wavs;          // record id -> WAV
  std::map<std::int64_t, std::string> attempt_wavs;  // attempt id -> WAV
  std::vector<auth::ChildCode> codes;
  std::vector<auth::AuditEntry> audit;        // entries whose actor is the child
  std::vector<auth::SessionRecord> sessions;  // the child's devices' sessions
};

json export_json(const ChildExport& e) {
  json list = json::array();
  for (const records::ErrorRecord& r : e.data.records) {
    json j = record_json(r);
    j["audio_s"] = r.audio_s;
    const auto wav = e.wavs.find(r.id);
    j["audio"] = wav == e.wavs.end() ? json(nullptr) : json(base64(wav->second));
    list.push_back(std::move(j));
  }
  json attempts = json::array();
  for (const records::SpokenAttempt& a : e.data.attempts) {
    json j = attempt_json(a);
    j["audio"] = base64(e.attempt_wavs.at(a.id));
    attempts.push_back(std::move(j));
  }
  json assignments = json::array();
  for (const records::Assignment& a : e.data.assignments) assignments.push_back(assignment_json(a));
  json drills = json::array();
  for (const records::Drill& d : e.data.drills) drills.push_back(drill_json(d));
  json plays = json::array();
  for (const records::Play& p : e.data.plays) plays.push_back(play_json(p));
  json codes = json::array();
  for (const auth::ChildCode& c : e.codes)
    codes.push_back({{"id", c.id}, {"issued_by", c.issued_by_user_id}, {"created_s", c.created_s}, {"expires_s", c.expires_s}});
  json own_entries = json::array();
  for (const auth::AuditEntry& a : e.audit)
    own_entries.push_back({{"id", a.id},
                           {"at_s", a.at_s},
                           {"action", a.action},
                           {"object_kind", a.object_kind},
                           {"object_id", a.object_id},
                           {"address", a.address}});
  json sessions = json::array();
  for (const auth::SessionRecord& s : e.sessions)
    sessions.push_back({{"id", s.id},
                        {"created_s", s.created_s},
                        {"last_seen_s", s.last_seen_s},
                        {"idle_expires_s", s.idle_expires_s},
                        {"absolute_expires_s", s.absolute_expires_s},
                        {"address", s.address},
                        {"room_only", s.room_only}});
  return {{"child", child_json(e.data.child)},     {"records", std::move(list)},      {"attempts", std::move(attempts)},
          {"assignments", std::move(assignments)}, {"drills", std::move(drills)},     {"plays", std::move(plays)},
          {"child_codes", std::move(codes)},       {"audit", std::move(own_entries)}, {"sessions", std::move(sessions)}};
}

// With the lock held: the child's data, the WAVs of its records and spoken attempts and its codes, the export audited.
std::expected<ChildExport, ApiResponse> read_export(store::Database& db, const auth::Session& session, const ApiRequest& req,
                                                    const records::Child& child) {
  records::Records store(db);
  auto data = store.child_data(child.id);
  if (!data) return std::unexpected(records_error(data.error()));
  ChildExport out{std::move(*data), {}, {}, {}, {}, {}};
  for (const records::ErrorRecord& r : out.data.records) {
    if (r.audio_bytes == 0) continue;
    auto wav = store.audio(child.id, r.id);
    if (!wav) return std::unexpected(records_error(wav.error()));
    out.wavs.emplace(r.id, std::move(*wav));
  }
  for (const records::SpokenAttempt& a : out.data.attempts) {
    auto wav = store.attempt_audio(child.id, a.id);
    if (!wav) return std::unexpected(records_error(wav.error()));
    out.attempt_wavs.emplace(a.id, std::move(*wav));
  }
  auto codes = auth::Accounts(db).list_child_codes(child.id);
  if (!codes) return std::unexpected(auth_error(codes.error()));
  out.codes = std::move(*codes);
  // The child's own entries are read before this export's own is appended (its actor is the caller, not the child).
  auto own = auth::AuditLog(db).by_actor(child.id);
  if (!own) return std::unexpected(auth_error(own.error()));
  out.audit = std::move(*own);
  auto sessions = auth::Accounts(db).list_sessions(child.id);
  if (!sessions) return std::unexpected(auth_error(sessions.error()));
  out.sessions = std::move(*sessions);
  if (!audit(db, session.user.id, "export", "child", child.id, req.remote_address)) return std::unexpected(audit_refused());
  return out;
}

}  // namespace

// GET /children: the caller's children (an admin's: all), each read audited.
ApiResponse RecordsHandlers::list_children(const auth::Session& session, const ApiRequest& req) {
  std::lock_guard lock(mutex());
  auto list = store().list_children(is_teacher(session) ? session.user.id : 0);
  if (!list) return records_error(list.error());
  auto [out, ids] = listed(*list, child_json);
  if (!audit_reads(session, req, "child", ids)) return audit_refused();
  return private_json(200, {{"children", std::move(out)}});
}

// POST /children: a teacher becomes the child's teacher; only an admin names teachers.
ApiResponse RecordsHandlers::create_child(const auth::Session& session, const ApiRequest& req) {
  auto body = http::parse_json_body(req);
  if (!body) return body.error();
  auto child = new_child(*body);
  if (!child) return child.error();
  if (is_teacher(session)) {
    if (body->contains("teacher_ids")) return teachers_are_admins();
    child->teacher_ids = {session.user.id};
  }
  std::lock_guard lock(mutex());
  auto made =
      audited(audit_as(session, req, "create", "child"), id_of, [&] { return store().add_child(*child, session.user.id, now_s()); });
  if (!made) return made.error();
  return created(fmt::format("/api/v1/children/{}", made->id), {{"child", child_json(*made)}});
}

ApiResponse RecordsHandlers::child(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    if (!audit(db(), session.user.id, "read", "child", child.id, req.remote_address)) return audit_refused();
    return private_json(200, {{"child", child_json(child)}});
  });
}

ApiResponse RecordsHandlers::update_child(const auth::Session& session, const ApiRequest& req) {
  auto patch = read_body(req, child_patch);
  if (!patch) return patch.error();
  if (patch->teacher_ids && is_teacher(session)) return teachers_are_admins();
  return with_child(session, req, [&](const records::Child& child) {
    auto updated = audited(audit_as(session, req, "update", "child"), child.id, [&] { return store().update_child(child.id, *patch); });
    if (!updated) return updated.error();
    return private_json(200, {{"child", child_json(*updated)}});
  });
}

// DELETE /children/{id}: the child's user and everything of it (records/records.hpp erase_child).
ApiResponse RecordsHandlers::erase_child(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    auto erased = audited(audit_as(session, req, "erase", "child"), child.id, [&] { return store().erase_child(child.id); });
    if (!erased) return erased.error();
    // erase_child's own checkpoint ran inside audited()'s transaction, before the commit: the WAL is emptied
    // now, so that no copy of the erased pages stays in it (best effort, as there; retention retries hourly).
    (void)store().truncate_wal();
    return no_content();
  });
}

// GET /children/{id}/export: everything stored about the child, audio as base64. Read (and audited) under the
// lock; encoded (base64 of every WAV, the dump) after it, so that a large export does not hold up every other
// request's session check.
ApiResponse RecordsHandlers::export_child(const auth::Session& session, const ApiRequest& req) {
  auto read = with_child(session, req, [&](const records::Child& child) { return read_export(db(), session, req, child); });
  if (!read) return read.error();
  return private_json(200, export_json(*read));
}

// POST /children/{id}/codes: a code for the child's devices, shown in this answer only.
ApiResponse RecordsHandlers::issue_code(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    auto code = audited(
        audit_as(session, req, "issue_code", "child_code"), child.id,
        [&] { return auth::Accounts(db()).issue_child_code(child.id, session.user.id, now_s()); }, auth_error);
    if (!code) return code.error();
    return private_json(201, {{"code", code->code}, {"expires_s", code->info.expires_s}});
  });
}

// DELETE /children/{id}/codes: every code goes and every device of the child signs out.
ApiResponse RecordsHandlers::revoke_codes(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    auto revoked = audited(
        audit_as(session, req, "revoke_codes", "child_code"), child.id, [&] { return auth::Accounts(db()).revoke_child_codes(child.id); },
        auth_error);
    if (!revoked) return revoked.error();
    return private_json(200, {{"revoked", *revoked}});
  });
}

}  // namespace fayin::api
