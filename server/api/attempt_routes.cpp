// A child's spoken attempts (record and compare, docs/records.md): the child's device uploads the WAV it recorded
// of a drill item (POST /me/assignments/{id}/attempts?item=N) and plays it back (GET /me/attempts/{id}/audio); the
// child's teachers list and play them (/children/{id}/attempts) and make an error record of one in one step.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <limits>
#include <string>

#include "api/json_fields.hpp"
#include "api/records_handlers.hpp"
#include "api/records_json.hpp"
#include "http/json_body.hpp"

namespace fayin::api {
namespace {

using nlohmann::json;

// ?item=N (0-based, required) and ?which=0|1 (the item's text, or the one it is paired with; 0 when absent).
std::expected<std::pair<int, int>, ApiResponse> attempt_query(const ApiRequest& req) {
  const auto number = [&](const char* key, std::int64_t max, std::int64_t fallback) -> std::expected<int, ApiResponse> {
    const auto it = req.query.find(key);
    if (it == req.query.end()) {
      if (fallback >= 0) return static_cast<int>(fallback);
      return std::unexpected(invalid(fmt::format("{}: the query parameter is required (?item=0 for the drill's first item)", key)));
    }
    std::int64_t v = 0;
    if (!parse_integer(it->second, v) || v < 0 || v > max)
      return std::unexpected(invalid(fmt::format("{}: '{}' is not an integer 0-{}", key, it->second.substr(0, 16), max)));
    return static_cast<int>(v);
  };
  auto item = number("item", static_cast<std::int64_t>(records::kMaxDrillItems) - 1, -1);
  if (!item) return std::unexpected(item.error());
  auto which = number("which", 1, 0);
  if (!which) return std::unexpected(which.error());
  return std::pair{*item, *which};
}

struct AttemptVerdict {
  std::string produced;
  std::string note;
};

std::expected<AttemptVerdict, ApiResponse> attempt_verdict(const json& body) {
  JsonFields f(body, "", {"produced", "note"});
  const auto produced = f.text("produced");
  const auto note = f.text("note", false);
  if (!f.ok()) return std::unexpected(f.error());
  return AttemptVerdict{*produced, note.value_or("")};
}

ApiResponse wav_answer(std::string wav) {
  return ApiResponse{.status = 200, .content_type = "audio/wav", .body = std::move(wav), .headers = {}};
}

}  // namespace

// POST /me/assignments/{id}/attempts?item=N[&which=1]: the body is the WAV. The checks that need no store come
// first (type, size, the WAV, the query), then the assignment must be the child's.
ApiResponse RecordsHandlers::add_attempt(const auth::Session& session, const ApiRequest& req) {
  if (auto refused = refused_wav(req, WavUse::attempt)) return std::move(*refused);
  auto where = attempt_query(req);
  if (!where) return where.error();
  std::lock_guard lock(mutex());
  auto id = path_id(req, "id", "assignment");
  if (!id) return id.error();
  const std::int64_t child_id = session.user.id;
  auto made = audited(
      audit_as(session, req, "create", "attempt"), id_of,
      [&] { return store().add_attempt(child_id, *id, where->first, where->second, req.body, now_s()); },
      [&](const records::RecordsError& e) { return not_found_as(e, "assignment", *id); });
  if (!made) return made.error();
  return created(fmt::format("/api/v1/me/attempts/{}/audio", made->id), {{"attempt", attempt_json(*made)}});
}

// GET /me/attempts/{id}/audio: the child's own attempt, played back after the model.
ApiResponse RecordsHandlers::my_attempt_audio(const auth::Session& session, const ApiRequest& req) {
  std::lock_guard lock(mutex());
  auto id = path_id(req, "id", "attempt");
  if (!id) return id.error();
  auto wav = store().attempt_audio(session.user.id, *id);
  if (!wav) return not_found_as(wav.error(), "attempt", *id);
  if (!audit(db(), session.user.id, "read", "attempt", *id, req.remote_address)) return audit_refused();
  return wav_answer(std::move(*wav));
}

// DELETE /me/attempts/{id}: the child takes back its own attempt (a cough, a second try) until its teacher has made
// an error record of it: then 409, since the teacher's verdict was given on that recording.
ApiResponse RecordsHandlers::delete_my_attempt(const auth::Session& session, const ApiRequest& req) {
  std::lock_guard lock(mutex());
  auto id = path_id(req, "id", "attempt");
  if (!id) return id.error();
  const std::int64_t child_id = session.user.id;
  auto said = store().attempt(child_id, *id);
  if (!said) return not_found_as(said.error(), "attempt", *id);
  if (said->record_id != 0)
    return http::error_response(409, "attempt_reviewed",
                                fmt::format("attempt {}: an error record was made of it; it stays with the record", *id));
  auto done = audited(
      audit_as(session, req, "delete", "attempt"), *id, [&] { return store().delete_attempt(child_id, *id); },
      [&](const records::RecordsError& e) { return not_found_as(e, "attempt", *id); });
  if (!done) return done.error();
  (void)store().truncate_wal();  // after the commit, as the teacher's delete does
  return no_content();
}

ApiResponse RecordsHandlers::list_attempts(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    auto list = store().list_attempts(child.id);
    if (!list) return records_error(list.error());
    auto [out, ids] = listed(*list, attempt_json);
    if (!audit_reads(session, req, "attempt", ids, child.id)) return audit_refused();
    return private_json(200, {{"attempts", std::move(out)}});
  });
}

ApiResponse RecordsHandlers::attempt_audio(const auth::Session& session, const ApiRequest& req) {
  return with_child_item(session, req, "attempt", [&](const records::Child& child, std::int64_t id) {
    auto wav = store().attempt_audio(child.id, id);
    if (!wav) return not_found_as(wav.error(), "attempt", id);
    if (!audit(db(), session.user.id, "read", "attempt", id, req.remote_address)) return audit_refused();
    return wav_answer(std::move(*wav));
  });
}

ApiResponse RecordsHandlers::delete_attempt(const auth::Session& session, const ApiRequest& req) {
  return with_child_item(session, req, "attempt", [&](const records::Child& child, std::int64_t id) {
    auto done = audited(
        audit_as(session, req, "delete", "attempt"), id, [&] { return store().delete_attempt(child.id, id); },
        [&](const records::RecordsError& e) { return not_found_as(e, "attempt", id); });
    if (!done) return done.error();
    (void)store().truncate_wal();  // after the commit: the attempt's audio leaves the WAL too (best effort)
    return no_content();
  });
}

// POST /children/{id}/attempts/{attempt}/record {produced, note?}: the error record of the attempt with its audio,
// in one transaction with its audit entry; 409 when one was made of it already.
ApiResponse RecordsHandlers::record_attempt(const auth::Session& session, const ApiRequest& req) {
  auto verdict = read_body(req, attempt_verdict);
  if (!verdict) return verdict.error();
  return with_child_item(session, req, "attempt", [&](const records::Child& child, std::int64_t id) {
    auto made = audited(
        audit_as(session, req, "create", "record"), id_of,
        [&] { return store().record_attempt(child.id, id, verdict->produced, verdict->note, session.user.id, now_s()); },
        [&](const records::RecordsError& e) { return not_found_as(e, "attempt", id); });
    if (!made) return made.error();
    auto attempt = store().attempt(child.id, id);
    if (!attempt) return records_error(attempt.error());
    return private_json(201, {{"record", record_json(*made)}, {"attempt", attempt_json(*attempt)}});
  });
}

}  // namespace fayin::api
