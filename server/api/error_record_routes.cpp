// A child's error records under /api/v1/children/{id}/records (docs/records.md): listing, recording and deleting
// them, and the audio of an attempt (a WAV, not JSON).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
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

ApiResponse bad_query(std::string_view detail) { return http::error_response(400, "bad_query", detail); }

// The page a list asks for: ?limit=1-kMaxRecordPage (kDefaultRecordPage when absent) and ?before=<the `next` of the
// page before>. Any other parameter is refused, so that a misspelt one does not silently answer the first page.
struct PageQuery {
  std::size_t limit = records::kDefaultRecordPage;
  std::optional<records::RecordCursor> before;
};

std::expected<PageQuery, ApiResponse> page_query(const ApiRequest& req) {
  PageQuery page;
  for (const auto& [key, value] : req.query) {
    if (key == "limit") {
      if (!parse_integer(value, page.limit) || page.limit < 1 || page.limit > records::kMaxRecordPage)
        return std::unexpected(bad_query(fmt::format("limit: '{}' is not an integer 1-{}", value.substr(0, 16), records::kMaxRecordPage)));
    } else if (key == "before") {
      auto cursor = records::parse_record_cursor(value);
      if (!cursor) return std::unexpected(bad_query(cursor.error().message));
      page.before = std::move(*cursor);
    } else {
      return std::unexpected(bad_query(fmt::format("{}: unknown query parameter (limit and before are known)", key.substr(0, 32))));
    }
  }
  return page;
}

}  // namespace

// GET .../records[?limit=N][&before=CURSOR]: a page, newest first, with whether older records follow and the cursor
// that reads them; only the records answered are audited, one entry each.
ApiResponse RecordsHandlers::list_records(const auth::Session& session, const ApiRequest& req) {
  auto wanted = page_query(req);
  if (!wanted) return wanted.error();
  return with_child(session, req, [&](const records::Child& child) {
    auto page = store().record_page(child.id, wanted->limit, wanted->before);
    if (!page) return records_error(page.error());
    auto [out, ids] = listed(page->records, record_json);
    // An empty page is a look at the child too.
    if (!audit_reads(session, req, "record", ids, child.id)) return audit_refused();
    json next = nullptr;
    if (page->more) next = records::record_cursor(page->records.back());
    return private_json(200, {{"records", std::move(out)}, {"more", page->more}, {"next", std::move(next)}});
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

// GET .../records/{record}: one record, as the list shows it (the child's page reads the record an attempt was made
// into when no loaded page holds it), audited as a listed one is.
ApiResponse RecordsHandlers::get_record(const auth::Session& session, const ApiRequest& req) {
  return with_child_item(session, req, "record", [&](const records::Child& child, std::int64_t id) {
    auto found = store().record(child.id, id);
    if (!found) return not_found_as(found.error(), "record", id);
    if (!audit(db(), session.user.id, "read", "record", id, req.remote_address)) return audit_refused();
    return private_json(200, {{"record", record_json(*found)}});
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
