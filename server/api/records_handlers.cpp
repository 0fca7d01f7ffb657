// What the records handlers share: the HTTP answer of a records failure, who may reach which child and drill, a
// child's attempts for the analysis and the audit of reads.
#include "api/records_handlers.hpp"

#include <spdlog/spdlog.h>

#include "api/json_fields.hpp"
#include "http/json_body.hpp"

namespace fayin::api {

ApiResponse records_error(const records::RecordsError& e) { return error_answer(e); }

ApiResponse not_found_as(const records::RecordsError& e, std::string_view what, std::int64_t id) {
  return not_found_as(e, what, id, records_error);
}

namespace {

bool is_wav_type(std::string_view content_type) {
  const std::string type = http::media_type(content_type);
  return type == "audio/wav" || type == "audio/x-wav" || type == "audio/wave";
}

}  // namespace

std::optional<ApiResponse> refused_wav(const ApiRequest& req, WavUse use) {
  if (!is_wav_type(req.content_type))
    return http::error_response(
        415, "unsupported_media_type",
        fmt::format("audio: send the WAV as Content-Type audio/wav, not '{}'", std::string_view(req.content_type).substr(0, 64)));
  if (req.body.size() > records::kMaxAudioBytes)
    return http::error_response(413, "audio_too_large",
                                fmt::format("audio: {} bytes; at most {} are kept", req.body.size(), records::kMaxAudioBytes));
  if (use == WavUse::record) {
    if (auto wav = records::check_wav(req.body); !wav) return records_error(wav.error());
  } else if (auto wav = records::check_attempt_wav(req.body); !wav) {
    return records_error(wav.error());
  }
  return std::nullopt;
}

std::vector<records::Attempt> attempts_of(const std::vector<records::ErrorRecord>& list) {
  std::vector<records::Attempt> out;
  out.reserve(list.size());
  for (const records::ErrorRecord& r : list) out.push_back({r.target, r.produced, r.date, r.target_hanzi, r.produced_hanzi});
  return out;
}

std::expected<records::Child, ApiResponse> RecordsHandlers::reachable_child(const auth::Session& session, const ApiRequest& req) {
  auto id = path_id(req, "id", "child");
  if (!id) return std::unexpected(id.error());
  return reachable_child_id(session, *id);
}

std::expected<records::Child, ApiResponse> RecordsHandlers::reachable_child_id(const auth::Session& session, std::int64_t id) {
  if (is_teacher(session)) {
    auto mine = store().is_teacher_of(session.user.id, id);
    if (!mine) return std::unexpected(not_found_as(mine.error(), "child", id));
    if (!*mine) return std::unexpected(no_such("child", id));
  }
  auto child = store().child(id);
  if (!child) return std::unexpected(not_found_as(child.error(), "child", id));
  return std::move(*child);
}

std::expected<records::Drill, ApiResponse> RecordsHandlers::reachable_drill(const auth::Session& session, const ApiRequest& req) {
  auto id = path_id(req, "id", "drill");
  if (!id) return std::unexpected(id.error());
  return reachable_drill_id(session, *id);
}

std::expected<records::Drill, ApiResponse> RecordsHandlers::reachable_drill_id(const auth::Session& session, std::int64_t id) {
  auto drill = store().drill(id);
  if (!drill) return std::unexpected(not_found_as(drill.error(), "drill", id));
  if (is_teacher(session) && drill->created_by != session.user.id) return std::unexpected(no_such("drill", id));
  return std::move(*drill);
}

std::expected<std::pair<records::Child, std::vector<records::Attempt>>, ApiResponse> RecordsHandlers::child_attempts(
    const auth::Session& session, const ApiRequest& req) {
  return with_child(
      session, req,
      [&](const records::Child& child) -> std::expected<std::pair<records::Child, std::vector<records::Attempt>>, ApiResponse> {
        auto list = store().list_records(child.id);
        if (!list) return std::unexpected(records_error(list.error()));
        if (!audit(db(), session.user.id, "read", "analysis", child.id, req.remote_address)) return std::unexpected(audit_refused());
        return std::pair{child, attempts_of(*list)};
      });
}

bool RecordsHandlers::audit_reads(const auth::Session& session, const ApiRequest& req, std::string_view kind,
                                  const std::vector<std::int64_t>& ids, std::int64_t child_id) {
  if (ids.empty() && child_id != 0) return audit(db(), session.user.id, "read", "child", child_id, req.remote_address);
  bool all = true;
  const auto append_all = [&] {
    for (std::int64_t id : ids) all = audit(db(), session.user.id, "read", kind, id, req.remote_address) && all;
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
  if (!done) spdlog::error("event=audit_failed action=read object_kind={} count={} error=\"{}\"", kind, ids.size(), done.error().message);
  return done.has_value();
}

}  // namespace fayin::api
