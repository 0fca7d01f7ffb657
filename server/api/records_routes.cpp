#include "api/records_routes.hpp"

#include "api/records_handlers.hpp"

// Audit entries (docs/records.md "Audit"): one per object read or changed, with the object's own id: a list of
// records is one (read, record, id) per record listed, and a list of assignments likewise. The two kinds that
// stand for a collection of one child carry the child's id: analysis (the analysis, proposed drill and the
// weeks of progress) and child_code (issue_code, revoke_codes), since a child's codes have no single id and
// vanish when revoked. Drills are not a child's data: their changes are audited, their reads are not.
namespace fayin::api {

void add_records_routes(http::Router& router, RecordsServices services) {
  using H = RecordsHandlers;
  // staff(method, pattern, summary, handler) adds a route for admins and teachers, own(...) one for the signed-in
  // child's own assignments; their answers name children, so none is cached.
  const auto [staff, own] = private_route_group<H>(router, services, authorize_staff, authorize_child);
  staff("GET", "/api/v1/children", "List the caller's children", &H::list_children);
  staff("POST", "/api/v1/children", "Add a child (with consent)", &H::create_child);
  staff("GET", "/api/v1/children/{id}", "One child", &H::child);
  staff("PATCH", "/api/v1/children/{id}", "Change a child's pseudonym, birth year, hearing, notes or teachers", &H::update_child);
  staff("DELETE", "/api/v1/children/{id}", "Erase a child and everything stored about it", &H::erase_child);
  staff("GET", "/api/v1/children/{id}/export", "Everything stored about a child, as one JSON document", &H::export_child);
  staff("POST", "/api/v1/children/{id}/codes", "Issue a child code for the child's devices", &H::issue_code);
  staff("DELETE", "/api/v1/children/{id}/codes", "Revoke a child's codes and sign its devices out", &H::revoke_codes);
  staff("GET", "/api/v1/children/{id}/records", "A child's error records", &H::list_records);
  staff("POST", "/api/v1/children/{id}/records", "Record an attempt of a child", &H::add_record);
  staff("GET", "/api/v1/children/{id}/records/{record}", "One error record of a child", &H::get_record);
  staff("DELETE", "/api/v1/children/{id}/records/{record}", "Delete an error record", &H::delete_record);
  staff("PUT", "/api/v1/children/{id}/records/{record}/audio", "Store an attempt's audio (WAV)", &H::put_audio);
  staff("GET", "/api/v1/children/{id}/records/{record}/audio", "An attempt's audio (WAV)", &H::get_audio);
  staff("GET", "/api/v1/children/{id}/attempts", "A child's spoken attempts (record and compare)", &H::list_attempts);
  staff("GET", "/api/v1/children/{id}/attempts/{attempt}/audio", "A spoken attempt's audio (WAV)", &H::attempt_audio);
  staff("DELETE", "/api/v1/children/{id}/attempts/{attempt}", "Delete a spoken attempt", &H::delete_attempt);
  staff("POST", "/api/v1/children/{id}/attempts/{attempt}/record", "Make an error record of a spoken attempt, with its audio",
        &H::record_attempt);
  staff("GET", "/api/v1/children/{id}/analysis", "The analysis of a child's error records", &H::child_analysis);
  staff("GET", "/api/v1/analysis", "The analysis of a group of the caller's children", &H::group_analysis);
  staff("GET", "/api/v1/children/{id}/proposed-drill", "A drill proposed from a child's confusable pairs and fallible texts", &H::proposed);
  staff("GET", "/api/v1/children/{id}/assignments", "A child's assignments", &H::list_assignments);
  staff("POST", "/api/v1/children/{id}/assignments", "Assign a drill to a child", &H::assign);
  staff("DELETE", "/api/v1/children/{id}/assignments/{assignment}", "Withdraw an assignment", &H::unassign);
  staff("GET", "/api/v1/children/{id}/progress", "A child's assignments, plays and weekly error trend", &H::progress);
  staff("GET", "/api/v1/drills", "List drills (an admin's: all; a teacher's: their own)", &H::list_drills);
  staff("POST", "/api/v1/drills", "Create a drill", &H::create_drill);
  staff("GET", "/api/v1/drills/{id}", "One drill", &H::drill);
  staff("PUT", "/api/v1/drills/{id}", "Replace a drill", &H::replace_drill);
  staff("DELETE", "/api/v1/drills/{id}", "Delete a drill that is not assigned", &H::delete_drill);
  own("GET", "/api/v1/me/assignments", "The signed-in child's assignments with their drills", &H::my_assignments);
  own("POST", "/api/v1/me/assignments/{id}/plays", "The signed-in child's player logs a play or the completion", &H::play);
  own("POST", "/api/v1/me/assignments/{id}/attempts", "The signed-in child's recording of itself saying a drill item (WAV)",
      &H::add_attempt);
  own("GET", "/api/v1/me/attempts/{id}/audio", "The signed-in child's own spoken attempt (WAV)", &H::my_attempt_audio);
  own("DELETE", "/api/v1/me/attempts/{id}", "The signed-in child takes back its own spoken attempt", &H::delete_my_attempt);
}

}  // namespace fayin::api
