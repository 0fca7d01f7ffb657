// A child's error records under /api/v1/children/{id}/records (docs/records.md): listing, recording and deleting
// them, and the audio of an attempt (a WAV, not JSON).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>

#include "api/json_fields.hpp"
#include "api/records_handlers.hpp"
#include "api/records_json.hpp"
#include "http/json_body.hpp"

namespace fayin::api {
namespace {

using nlohmann::json;

bool is_wav_type(std::string_view content_type) {
  const std::string type = http::media_type(content_type);
  return type == "audio/wav" || type == "audio/x-wav" || type == "audio/wave";
}

std::expected<records::NewRecord, ApiResponse> new_record(const json& body) {
  JsonFields f(body, "", {"target", "produced", "date", "note"});
  const auto target = f.text("target");
  const auto produced = f.text("produced");
  const auto date = f.text("date", false);
  const auto note = f.text("note", false);
  if (!f.ok()) return std::unexpected(f.error());
  return records::NewRecord{.target = *target, .produced = *produced, .date = date.value_or(""), .note = note.value_or("")};
}

// What PUT .../audio refuses before it looks for the record: 415 for another type than a WAV, 413 over the limit,
// 422 for bytes that are not a WAV the clinic can play.
std::optional<ApiResponse> refused_audio(const ApiRequest& req) {
  if (!is_wav_type(req.content_type))
    return http::error_response(
        415, "unsupported_media_type",
        fmt::format("audio: send the WAV as Content-Type audio/wav, not '{}'", std::string_view(req.content_type).substr(0, 64)));
  if (req.body.size() > records::kMaxAudioBytes)
    return http::error_response(413, "audio_too_large",
                                fmt::format("audio: {} bytes; at most {} are kept", req.body.size(), records::kMaxAudioBytes));
  if (auto wav = records::check_wav(req.body); !wav) return records_error(wav.error());
  return std::nullopt;
}

}  // namespace

// Under the lock: body(child, record id) for the reachable child of the path and its {record}, else the 404.
template <typename Body>
ApiResponse RecordsHandlers::with_record(const auth::Session& session, const ApiRequest& req, Body&& body) {
  return with_child(session, req, [&](const records::Child& child) {
    auto id = path_id(req, "record", "record");
    if (!id) return id.error();
    return body(child, *id);
  });
}

ApiResponse RecordsHandlers::list_records(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    auto list = store().list_records(child.id);
    if (!list) return records_error(list.error());
    auto [out, ids] = listed(*list, record_json);
    // An empty list is a look at the child too.
    if (!audit_reads(session, req, "record", ids, child.id)) return audit_refused();
    return private_json(200, {{"records", std::move(out)}});
  });
}

ApiResponse RecordsHandlers::add_record(const auth::Session& session, const ApiRequest& req) {
  auto record = read_body(req, new_record);
  if (!record) return record.error();
  return with_child(session, req, [&](const records::Child& child) {
    auto made = audited(audit_as(session, req, "create", "record"), id_of,
                        [&] { return store().add_record(child.id, *record, session.user.id, now_s()); });
    if (!made) return made.error();
    return private_json(201, {{"record", record_json(*made)}});
  });
}

ApiResponse RecordsHandlers::delete_record(const auth::Session& session, const ApiRequest& req) {
  return with_record(session, req, [&](const records::Child& child, std::int64_t id) {
    auto done = audited(
        audit_as(session, req, "delete", "record"), id, [&] { return store().delete_record(child.id, id); },
        [&](const records::RecordsError& e) { return not_found_as(e, "record", id); });
    if (!done) return done.error();
    (void)store().truncate_wal();  // after the commit, as for an erase
    return no_content();
  });
}

// PUT .../audio: the attempt's WAV as the body (not JSON), refused_audio() first, then 404 for a record that is
// not the child's.
ApiResponse RecordsHandlers::put_audio(const auth::Session& session, const ApiRequest& req) {
  return with_record(session, req, [&](const records::Child& child, std::int64_t id) {
    if (auto refused = refused_audio(req)) return std::move(*refused);
    auto updated = audited(
        audit_as(session, req, "update", "audio"), id, [&] { return store().set_audio(child.id, id, req.body, now_s()); },
        [&](const records::RecordsError& e) { return not_found_as(e, "record", id); });
    if (!updated) return updated.error();
    return private_json(200, {{"record", record_json(*updated)}});
  });
}

ApiResponse RecordsHandlers::get_audio(const auth::Session& session, const ApiRequest& req) {
  return with_record(session, req, [&](const records::Child& child, std::int64_t id) {
    auto wav = store().audio(child.id, id);
    if (!wav) return not_found_as(wav.error(), "audio of record", id);
    if (!audit(db(), session.user.id, "read", "audio", id, req.remote_address)) return audit_refused();
    return ApiResponse{.status = 200, .content_type = "audio/wav", .body = std::move(*wav), .headers = {}};
  });
}

}  // namespace fayin::api
