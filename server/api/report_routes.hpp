#pragma once
// GET /api/v1/children/{id}/report.html: a child's printable progress report (api/report_html.hpp), for an admin
// and the child's own teachers (another teacher's child answers 404, like an id that does not exist). Its reads
// are audited as the record pages' are (docs/records.md): (read, child), (read, analysis) and one (read,
// assignment) per assignment, in one transaction, before anything is shown. The contact sheets of the assigned
// drills are drawn on the server and embedded, so the printed page needs nothing else; a server that cannot draw
// still answers the report, saying that the pictures are unavailable. No Beast.
#include "api/render_routes.hpp"
#include "http/router.hpp"

namespace fayin::api {

// The drills' clips are made on services.auth.work, never on a network thread.
void add_report_routes(http::Router& router, RenderServices services);

}  // namespace fayin::api
