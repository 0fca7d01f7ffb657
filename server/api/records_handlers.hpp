#pragma once
// The handlers of the records routes (api/records_routes.hpp), one class split by resource as server/records/
// splits Records: records_handlers.cpp (who may reach which child and drill: an admin any, a teacher their own, any
// other id answers the 404 of one that does not exist; the audit of reads), children_routes.cpp (children, their
// export and codes), error_record_routes.cpp (error records and attempt audio), attempt_routes.cpp (spoken attempts), analysis_routes.cpp
// (the analysis and the proposed drill), assignment_routes.cpp (assignments, progress and a child's plays) and drill_routes.cpp. Each
// handler answers (session, request) once the session is found (session_route()); records_routes.cpp adds them. No Beast.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <expected>
#include <mutex>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "api/auth_routes.hpp"
#include "api/json_fields.hpp"
#include "api/records_routes.hpp"
#include "api/route_helpers.hpp"
#include "records/analysis.hpp"
#include "records/records.hpp"

namespace fayin::api {

// One place maps a records failure to HTTP (records/records.hpp).
http::ApiResponse records_error(const records::RecordsError& e);

// A not_found of the store as the same 404 an unreachable id gets ("record 7: no such id"); other failures as
// records_error() maps them.
http::ApiResponse not_found_as(const records::RecordsError& e, std::string_view what, std::int64_t id);

// What an upload of a WAV (the body, not JSON) is refused for before its record or attempt is looked for, in this
// order: 415 for another type than audio/wav (audio/x-wav, audio/wave), 413 over records::kMaxAudioBytes, 422 for
// bytes that records::check_wav (a record's audio) or check_attempt_wav (a spoken attempt: its duration too) refuses.
enum class WavUse { record, attempt };
std::optional<http::ApiResponse> refused_wav(const http::ApiRequest& req, WavUse use);

inline bool is_teacher(const auth::Session& s) { return s.user.role == auth::Role::teacher; }

// The attempts of the paper's §2 analysis, from a child's error records.
std::vector<records::Attempt> attempts_of(const std::vector<records::ErrorRecord>& list);

// items as a JSON array of to_json(item), and their ids (for RecordsHandlers::audit_reads()).
template <typename T, typename ToJson>
std::pair<nlohmann::json, std::vector<std::int64_t>> listed(const std::vector<T>& items, ToJson&& to_json) {
  std::pair<nlohmann::json, std::vector<std::int64_t>> out{nlohmann::json::array(), {}};
  for (const T& item : items) {
    out.first.push_back(to_json(item));
    out.second.push_back(item.id);
  }
  return out;
}

class RecordsHandlers {
 public:
  explicit RecordsHandlers(RecordsServices s) : s_(s) {}

  // children_routes.cpp
  http::ApiResponse list_children(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse create_child(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse child(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse update_child(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse erase_child(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse export_child(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse issue_code(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse revoke_codes(const auth::Session& session, const http::ApiRequest& req);
  // error_record_routes.cpp
  http::ApiResponse list_records(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse add_record(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse get_record(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse delete_record(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse put_audio(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse get_audio(const auth::Session& session, const http::ApiRequest& req);
  // attempt_routes.cpp
  http::ApiResponse add_attempt(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse my_attempt_audio(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse delete_my_attempt(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse list_attempts(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse attempt_audio(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse delete_attempt(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse record_attempt(const auth::Session& session, const http::ApiRequest& req);
  // analysis_routes.cpp
  http::ApiResponse child_analysis(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse group_analysis(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse proposed(const auth::Session& session, const http::ApiRequest& req);
  // assignment_routes.cpp
  http::ApiResponse list_assignments(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse assign(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse unassign(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse progress(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse my_assignments(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse play(const auth::Session& session, const http::ApiRequest& req);
  // drill_routes.cpp
  http::ApiResponse list_drills(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse create_drill(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse drill(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse replace_drill(const auth::Session& session, const http::ApiRequest& req);
  http::ApiResponse delete_drill(const auth::Session& session, const http::ApiRequest& req);

 private:
  // The connection (its namespace in full, as store() is a member here), its lock and the records on it.
  fayin::store::Database& db() { return s_.auth.db; }
  std::mutex& mutex() { return s_.auth.db_mutex; }
  records::Records store() { return records::Records(db()); }

  // api::audited() on the records' connection: a refusal answered as records_error() maps it, or as_answer.
  template <typename Object, typename Change, typename AsAnswer = decltype(&records_error)>
  auto audited(const AuditAs& as, Object object, Change&& change, AsAnswer as_answer = records_error) {
    return api::audited(db(), as, object, std::forward<Change>(change), as_answer);
  }

  // With the lock held: the child, or the drill, when the session may reach it, else the same 404 as for an id that
  // does not exist; of the path's {id}, or of an id.
  std::expected<records::Child, http::ApiResponse> reachable_child(const auth::Session& session, const http::ApiRequest& req);
  std::expected<records::Child, http::ApiResponse> reachable_child_id(const auth::Session& session, std::int64_t id);
  std::expected<records::Drill, http::ApiResponse> reachable_drill(const auth::Session& session, const http::ApiRequest& req);
  std::expected<records::Drill, http::ApiResponse> reachable_drill_id(const auth::Session& session, std::int64_t id);

  // Under the lock: body(child) for the child of the path's {id} when the session may reach it, else that 404; as
  // what body returns (an ApiResponse, or a std::expected<T, ApiResponse>).
  template <typename Body>
  auto with_child(const auth::Session& session, const http::ApiRequest& req, Body&& body) {
    return with_found(
        mutex(), [&] { return reachable_child(session, req); }, std::forward<Body>(body));
  }

  // Under the lock: body(drill) for the drill of the path's {id}, as with_child() does for a child.
  template <typename Body>
  auto with_drill(const auth::Session& session, const http::ApiRequest& req, Body&& body) {
    return with_found(
        mutex(), [&] { return reachable_drill(session, req); }, std::forward<Body>(body));
  }

  // Under the lock: body(child, id) for the reachable child of the path and the id in its {key} ("record" in
  // .../records/{record}, "attempt"), else the 404 of either. Whether the id is the child's, body's store call says.
  template <typename Body>
  http::ApiResponse with_child_item(const auth::Session& session, const http::ApiRequest& req, const char* key, Body&& body) {
    return with_child(session, req, [&](const records::Child& child) {
      auto id = path_id(req, key, key);
      if (!id) return id.error();
      return body(child, *id);
    });
  }

  // The reachable child of the path and its attempts, the analysis read audited; the lock is released on return,
  // so that the analysis runs without it.
  std::expected<std::pair<records::Child, std::vector<records::Attempt>>, http::ApiResponse> child_attempts(const auth::Session& session,
                                                                                                            const http::ApiRequest& req);

  // Under the lock: the ids of a group (wanted, each reachable, or all the caller's children) and their attempts,
  // the analysis of each audited (analysis_routes.cpp).
  std::expected<std::pair<std::vector<std::int64_t>, std::vector<records::Attempt>>, http::ApiResponse> group_attempts(
      const auth::Session& session, const http::ApiRequest& req, const std::optional<std::vector<std::int64_t>>& wanted);

  // With the lock held: a child's assignments as JSON, each read audited; with_drill for the child's own player,
  // which also lists the ones not completed first (assignment_routes.cpp).
  std::expected<nlohmann::json, http::ApiResponse> assignments_json(const auth::Session& session, const http::ApiRequest& req,
                                                                    std::int64_t child_id, bool with_drill);

  // With the lock held: the read of the objects of kind that ids name, one audit entry per id in one transaction
  // (one sync of the log, not one per entry); an empty list of a child's objects is a look at the child, one entry
  // (read, child, child_id), when child_id is given. Whether every entry was written (none: true).
  bool audit_reads(const auth::Session& session, const http::ApiRequest& req, std::string_view kind, const std::vector<std::int64_t>& ids,
                   std::int64_t child_id = 0);

  RecordsServices s_;
};

}  // namespace fayin::api
