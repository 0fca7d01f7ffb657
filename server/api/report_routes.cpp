#include "api/report_routes.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "api/clip_lookup.hpp"
#include "api/json_fields.hpp"
#include "api/records_handlers.hpp"
#include "api/report_html.hpp"
#include "api/route_helpers.hpp"
#include "http/security_headers.hpp"
#include "records/analysis.hpp"
#include "records/records.hpp"
#include "render/render_service.hpp"

namespace fayin::api {
namespace {

// The report's sheets are asked for at once: they must leave room in the render queue for everyone else's pictures.
static_assert(kMaxReportSheets <= render::kMaxPendingRenders / 2);

// Why a report_sheet_choices left a drill's sheet g out: every drill's first comes before any drill's second.
std::string left_out(std::size_t g) {
  if (g == 0) return fmt::format("only the first {} drills of a report get a picture", kMaxReportSheets);
  return fmt::format("a report draws at most {} pictures, every drill's first before any drill's second", kMaxReportSheets);
}

ApiResponse store_error(const records::RecordsError& e, std::int64_t child_id) {
  if (e.kind == records::RecordsError::Kind::not_found) return no_such("child", child_id);
  return http::error_response(500, "store_failed", e.message);
}

// One report on its way: the data read, the drills' pictures as they arrive (from the work queue and the render
// thread), and the answer, sent once when the last picture is in.
struct ReportJob {
  ProgressReport report;
  Respond respond;
  std::mutex mutex;  // report.sheets, written from several threads
  std::atomic<std::size_t> waiting{0};

  void finish() {
    ApiResponse r;
    r.content_type = "text/html; charset=utf-8";
    {
      std::lock_guard lock(mutex);
      r.body = progress_report_html(report);
    }
    r.headers.emplace_back("Cache-Control", "no-store");
    r.headers.emplace_back("Content-Security-Policy", std::string(http::kNoScriptPolicy));
    respond(std::move(r));
  }

  void picture(const SheetKey& key, SheetPicture p) {
    std::lock_guard lock(mutex);
    report.sheets[key] = std::move(p);
  }
};

class ReportHandlers : public std::enable_shared_from_this<ReportHandlers> {
 public:
  explicit ReportHandlers(RenderServices s) : s_(s) {}

  void report(const ApiRequest& req, Respond respond) {
    auto session = authorize_staff(s_.auth, req);
    if (!session) return respond(session.error());
    auto id = path_id(req, "id", "child");
    if (!id) return respond(id.error());
    auto job = std::make_shared<ReportJob>();
    job->respond = std::move(respond);
    {
      std::lock_guard lock(s_.auth.db_mutex);
      records::Records store(s_.auth.db);
      if (session->user.role == auth::Role::teacher) {
        auto mine = store.is_teacher_of(session->user.id, *id);
        if (!mine) return job->respond(store_error(mine.error(), *id));
        if (!*mine) return job->respond(no_such("child", *id));
      }
      auto data = store.child_data(*id);
      if (!data) return job->respond(store_error(data.error(), *id));
      if (!audit_report(*session, req, *data)) return job->respond(audit_refused());
      job->report.data = std::move(*data);
    }
    job->report.analysis = records::analyse(attempts_of(job->report.data.records));
    job->report.printed_date = records::utc_date(now_s());
    if (job->report.data.drills.empty()) return job->finish();
    if (!rendering_on(s_)) {
      job->report.pictures_off = rendering_off_reason(s_);
      return job->finish();
    }
    // The job holds the handlers: the router may go before the work queue's last job (cli/serve_command.cpp).
    const bool taken = s_.auth.work.post([self = shared_from_this(), job] { self->draw_sheets(job); });
    if (!taken) {
      job->report.pictures_off = "the server is busy making clips; open the report again in a moment";
      job->finish();
    }
  }

 private:
  // With the lock held: the reads the report shows, as the record pages audit them, all or none.
  bool audit_report(const auth::Session& session, const ApiRequest& req, const records::ChildData& data) {
    bool all = true;
    auto done = s_.auth.db.transaction([&]() -> std::expected<void, store::StoreError> {
      all = audit(s_.auth.db, session.user.id, "read", "child", data.child.id, req.remote_address) && all;
      all = audit(s_.auth.db, session.user.id, "read", "analysis", data.child.id, req.remote_address) && all;
      for (const records::Assignment& a : data.assignments)
        all = audit(s_.auth.db, session.user.id, "read", "assignment", a.id, req.remote_address) && all;
      for (const records::SpokenAttempt& a : report_attempts(data.attempts))
        all = audit(s_.auth.db, session.user.id, "read", "attempt", a.id, req.remote_address) && all;
      if (!all) return std::unexpected(store::StoreError{"an audit entry could not be written"});
      return {};
    });
    if (!done)
      spdlog::error("event=audit_failed action=read object_kind=report child={} error=\"{}\"", data.child.id, done.error().message);
    return done.has_value();
  }

  // On the work queue: the clip of each sheet the report draws (made, or found in the cache), then all their
  // pictures asked for at once; the last one in sends the page. The sheets left out say why.
  void draw_sheets(const std::shared_ptr<ReportJob>& job) {
    const std::vector<records::Drill>& drills = job->report.data.drills;
    std::vector<std::vector<std::string>> texts;
    for (const records::Drill& drill : drills) texts.push_back(drill_sheet_texts(drill));
    const std::vector<SheetChoice> chosen = report_sheet_choices(texts);
    for (std::size_t d = 0; d < drills.size(); ++d)
      for (std::size_t g = 0; g < texts[d].size(); ++g) {
        if (std::find(chosen.begin(), chosen.end(), SheetChoice{d, g}) != chosen.end()) continue;
        job->picture({drills[d].id, g}, {"", left_out(g)});
      }
    std::vector<std::pair<SheetKey, std::shared_ptr<const stream::Clip>>> clips;
    for (const SheetChoice& c : chosen) {
      const SheetKey key{drills[c.drill].id, c.group};
      stream::ClipRequest request;
      request.text = texts[c.drill][c.group];
      auto identity = s_.maker.identify(request);
      if (!identity) {
        job->picture(key, {"", identity.error().message});
        continue;
      }
      stream::ClipCache::Lookup found = s_.cache.get_or_make(*identity, [this, &request] { return s_.maker.make(request); });
      if (!found.clip) {
        job->picture(key, {"", found.clip.error().message});
        continue;
      }
      count_clip_lookup(s_.metrics, s_.cache, found.hit);
      clips.emplace_back(key, std::move(*found.clip));
    }
    if (clips.empty()) return job->finish();
    job->waiting.store(clips.size());
    for (auto& [key, clip] : clips)
      s_.render->sheet_png(std::move(clip), [job, key, metrics = &s_.metrics](render::RenderResult result) {
        if (result) {
          metrics->renders.fetch_add(1, std::memory_order_relaxed);
          job->picture(key, {std::move(*result), ""});
        } else {
          if (result.error().kind == render::RenderError::Kind::busy) metrics->render_queue_busy.fetch_add(1, std::memory_order_relaxed);
          job->picture(key, {"", result.error().message});
        }
        if (job->waiting.fetch_sub(1) == 1) job->finish();
      });
  }

  RenderServices s_;
};

}  // namespace

void add_report_routes(http::Router& router, RenderServices services) {
  auto h = std::make_shared<ReportHandlers>(services);
  router.add("GET", "/api/v1/children/{id}/report.html", "A child's printable progress report (HTML)",
             private_answers(bind_member(h, &ReportHandlers::report)));
}

}  // namespace fayin::api
