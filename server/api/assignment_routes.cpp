// Drills assigned to a child under /api/v1 (docs/records.md): a child's assignments, assigning and withdrawing one,
// the child's progress (assignments, plays and the weekly error trend), and the signed-in child's own assignments
// and the plays its player logs.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "api/json_fields.hpp"
#include "api/records_handlers.hpp"
#include "api/records_json.hpp"

namespace fayin::api {
namespace {

using nlohmann::json;

struct NewAssignment {
  std::int64_t drill_id = 0;
  std::string due_date;
};

std::expected<NewAssignment, ApiResponse> new_assignment(const json& body) {
  JsonFields f(body, "", {"drill_id", "due_date"});
  const auto drill = f.integer("drill_id", 1, std::numeric_limits<std::int64_t>::max());
  const auto due = f.text("due_date");
  if (!f.ok()) return std::unexpected(f.error());
  return NewAssignment{*drill, *due};
}

struct NewPlay {
  records::PlayEvent event = records::PlayEvent::play;
  int item = -1;
};

std::expected<NewPlay, ApiResponse> new_play(const json& body) {
  JsonFields f(body, "", {"event", "item"});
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

}  // namespace

ApiResponse RecordsHandlers::list_assignments(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    auto list = assignments_json(session, req, child.id, false);
    if (!list) return list.error();
    return private_json(200, {{"assignments", std::move(*list)}});
  });
}

ApiResponse RecordsHandlers::assign(const auth::Session& session, const ApiRequest& req) {
  auto wanted = read_body(req, new_assignment);
  if (!wanted) return wanted.error();
  return with_child(session, req, [&](const records::Child& child) {
    // A drill the caller may not reach is a bad value of the body, not a missing path.
    if (auto drill = reachable_drill_id(session, wanted->drill_id); !drill) {
      if (drill.error().status != 404) return drill.error();
      return invalid(fmt::format("drill_id: no drill {}{}", wanted->drill_id, is_teacher(session) ? " of yours" : ""));
    }
    auto made = audited(audit_as(session, req, "create", "assignment"), id_of,
                        [&] { return store().assign(child.id, wanted->drill_id, wanted->due_date, session.user.id, now_s()); });
    if (!made) return made.error();
    return private_json(201, {{"assignment", assignment_json(*made)}});
  });
}

ApiResponse RecordsHandlers::unassign(const auth::Session& session, const ApiRequest& req) {
  return with_child(session, req, [&](const records::Child& child) {
    auto id = path_id(req, "assignment", "assignment");
    if (!id) return id.error();
    auto done = audited(
        audit_as(session, req, "delete", "assignment"), *id, [&] { return store().delete_assignment(child.id, *id); },
        [&](const records::RecordsError& e) { return not_found_as(e, "assignment", *id); });
    if (!done) return done.error();
    return no_content();
  });
}

// GET /children/{id}/progress: the assignments with their plays, and the weekly error trend.
ApiResponse RecordsHandlers::progress(const auth::Session& session, const ApiRequest& req) {
  auto attempts = child_attempts(session, req);
  if (!attempts) return attempts.error();
  // Asked again under this lock: the teacher may have been taken off the child since the first.
  auto assignments = with_child(session, req, [&](const records::Child& child) { return assignments_json(session, req, child.id, false); });
  if (!assignments) return assignments.error();
  const records::Analysis analysis = records::analyse(attempts->second);
  return private_json(
      200, {{"assignments", std::move(*assignments)}, {"weeks", weeks_json(analysis.weeks)}, {"units", units_json(analysis.units)}});
}

// GET /me/assignments: the signed-in child's own, not completed first, each with its drill.
ApiResponse RecordsHandlers::my_assignments(const auth::Session& session, const ApiRequest& req) {
  std::lock_guard lock(mutex());
  auto list = assignments_json(session, req, session.user.id, true);
  if (!list) return list.error();
  return private_json(200, {{"assignments", std::move(*list)}});
}

// POST /me/assignments/{id}/plays: the child's player logs a play of an item or the drill's completion.
ApiResponse RecordsHandlers::play(const auth::Session& session, const ApiRequest& req) {
  auto play = read_body(req, new_play);
  if (!play) return play.error();
  std::lock_guard lock(mutex());
  auto id = path_id(req, "id", "assignment");
  if (!id) return id.error();
  const std::int64_t child_id = session.user.id;
  auto before = store().assignment(child_id, *id);
  if (!before) return not_found_as(before.error(), "assignment", *id);
  if (play->event == records::PlayEvent::play && play->item >= before->item_count)
    return invalid(fmt::format("item: {} is not 0-{} (the drill's items)", play->item, before->item_count - 1));
  auto logged = audited(audit_as(session, req, play->event == records::PlayEvent::play ? "play" : "complete", "assignment"), *id,
                        [&] { return store().log_play(child_id, *id, play->event, play->item, now_s()); });
  if (!logged) return logged.error();
  auto after = store().assignment(child_id, *id);
  if (!after) return records_error(after.error());
  return private_json(201, {{"play", play_json(*logged)}, {"assignment", assignment_json(*after)}});
}

// With the lock held: a child's assignments as JSON, each read audited; with_drill for the child's own
// player, which also lists the ones not completed first.
std::expected<json, ApiResponse> RecordsHandlers::assignments_json(const auth::Session& session, const ApiRequest& req,
                                                                   std::int64_t child_id, bool with_drill) {
  auto list = store().list_assignments(child_id);
  if (!list) return std::unexpected(records_error(list.error()));
  if (with_drill) std::stable_partition(list->begin(), list->end(), [](const records::Assignment& a) { return a.completed_s == 0; });
  auto [out, ids] = listed(*list, assignment_json);
  for (std::size_t i = 0; with_drill && i < list->size(); ++i) {
    auto drill = store().drill((*list)[i].drill_id);
    if (!drill) return std::unexpected(records_error(drill.error()));
    out[i]["drill"] = drill_json(*drill);
  }
  if (!audit_reads(session, req, "assignment", ids, child_id)) return std::unexpected(audit_refused());
  return json(std::move(out));
}

}  // namespace fayin::api
