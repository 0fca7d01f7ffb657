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

std::expected<records::NewRecord, ApiResponse> new_record(const json& body) {
  JsonFields f(body, "", {"target", "produced", "date", "note"});
  const auto target = f.text("target");
  const auto produced = f.text("produced");
  const auto date = f.text("date", false);
  const auto note = f.text("note", false);
  if (!f.ok()) return std::unexpected(f.error());
  return records::NewRecord{.target = *target, .produced = *produced, .date = date.value_or(""), .note = note.value_or("")};
}

}  // namespace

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
  return with_child_item(session, req, "record", [&](const records::Child& child, std::int64_t id) {
    auto done = audited(
        audit_as(session, req, "delete", "record"), id, [&] { return store().delete_record(child.id, id); },
        [&](const records::RecordsError& e) { return not_found_as(e, "record", id); });
    if (!done) return done.error();
    (void)store().truncate_wal();  // after the commit, as for an erase
    return no_content();
  });
}

// PUT .../audio: the attempt's WAV as the body (not JSON), refused_wav() first, then 404 for a record that is
// not the child's.
ApiResponse RecordsHandlers::put_audio(const auth::Session& session, const ApiRequest& req) {
  return with_child_item(session, req, "record", [&](const records::Child& child, std::int64_t id) {
    if (auto refused = refused_wav(req, WavUse::record)) return std::move(*refused);
    auto updated = audited(
        audit_as(session, req, "update", "audio"), id, [&] { return store().set_audio(child.id, id, req.body, now_s()); },
        [&](const records::RecordsError& e) { return not_found_as(e, "record", id); });
    if (!updated) return updated.error();
    return private_json(200, {{"record", record_json(*updated)}});
  });
}

ApiResponse RecordsHandlers::get_audio(const auth::Session& session, const ApiRequest& req) {
  return with_child_item(session, req, "record", [&](const records::Child& child, std::int64_t id) {
    auto wav = store().audio(child.id, id);
    if (!wav) return not_found_as(wav.error(), "audio of record", id);
    if (!audit(db(), session.user.id, "read", "audio", id, req.remote_address)) return audit_refused();
    return ApiResponse{.status = 200, .content_type = "audio/wav", .body = std::move(*wav), .headers = {}};
  });
}

}  // namespace fayin::api
