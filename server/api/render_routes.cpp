#include "api/render_routes.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "api/clip_lookup.hpp"
#include "api/route_helpers.hpp"
#include "render/render_service.hpp"

namespace fayin::api {
namespace {

ApiResponse bad_query(std::string_view detail) { return http::error_response(400, "bad_query", detail); }

ApiResponse png_response(std::string png) {
  ApiResponse r;
  r.content_type = "image/png";
  r.body = std::move(png);
  r.headers.emplace_back("Cache-Control", std::string(kPictureCacheControl));
  return r;
}

// The query of a frame: t, view and the image size, each named when it is wrong.
struct FrameQuery {
  double t_s = 0.0;
  render::View view = render::View::front;
  int width = render::kDefaultImageWidth;
  int height = render::kDefaultImageHeight;
};

std::expected<int, ApiResponse> image_side(const ApiRequest& req, const char* key, int fallback) {
  const auto it = req.query.find(key);
  if (it == req.query.end()) return fallback;
  int side = 0;
  if (!parse_integer(it->second, side) || side < render::kMinImageSide || side > render::kMaxImageSide)
    return std::unexpected(bad_query(
        fmt::format("{}: '{}' is not an integer {}-{}", key, it->second.substr(0, 32), render::kMinImageSide, render::kMaxImageSide)));
  return side;
}

std::expected<FrameQuery, ApiResponse> frame_query(const ApiRequest& req) {
  for (const auto& [key, value] : req.query)
    if (key != "t" && key != "view" && key != "width" && key != "height")
      return std::unexpected(bad_query(fmt::format("query: unknown parameter '{}' (t, view, width, height are known)", key.substr(0, 32))));
  FrameQuery q;
  const auto t = req.query.find("t");
  if (t == req.query.end()) return std::unexpected(bad_query("t: the time in the clip, in seconds, is required"));
  const std::string& text = t->second;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), q.t_s);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(q.t_s) || q.t_s < 0)
    return std::unexpected(bad_query(fmt::format("t: '{}' is not a time in seconds (a number >= 0)", text.substr(0, 32))));
  if (const auto v = req.query.find("view"); v != req.query.end()) {
    const auto view = render::parse_view(v->second);
    if (!view) return std::unexpected(bad_query(fmt::format("view: '{}' is not front, side, mid or both", v->second.substr(0, 32))));
    q.view = *view;
  }
  auto width = image_side(req, "width", render::kDefaultImageWidth);
  if (!width) return std::unexpected(width.error());
  auto height = image_side(req, "height", render::kDefaultImageHeight);
  if (!height) return std::unexpected(height.error());
  q.width = *width;
  q.height = *height;
  return q;
}

class RenderHandlers {
 public:
  explicit RenderHandlers(RenderServices s) : s_(s) {}

  void frame(const ApiRequest& req, Respond respond) {
    auto query = frame_query(req);
    if (!query) return respond(query.error());
    auto clip = cached_clip(s_.cache, req);
    if (!clip) return respond(clip.error());
    if (auto wrong = render::check_frame_request(**clip, query->t_s, query->width, query->height))
      return respond(bad_query(wrong->message));
    if (!rendering_on(s_)) return respond(rendering_unavailable(s_));
    s_.render->frame_png(std::move(*clip), query->t_s, query->view, query->width, query->height, done(std::move(respond)));
  }

  void sheet(const ApiRequest& req, Respond respond) {
    if (!req.query.empty())
      return respond(bad_query(fmt::format("query: unknown parameter '{}' (a sheet takes none)", req.query.begin()->first.substr(0, 32))));
    auto clip = cached_clip(s_.cache, req);
    if (!clip) return respond(clip.error());
    if (!rendering_on(s_)) return respond(rendering_unavailable(s_));
    s_.render->sheet_png(std::move(*clip), done(std::move(respond)));
  }

 private:
  // The answer of one render, from whichever thread the renderer calls back on.
  std::function<void(render::RenderResult)> done(Respond respond) {
    return [respond = std::move(respond), metrics = &s_.metrics](render::RenderResult result) {
      if (result) {
        metrics->renders.fetch_add(1, std::memory_order_relaxed);
        return respond(png_response(std::move(*result)));
      }
      using Kind = render::RenderError::Kind;
      switch (result.error().kind) {
        case Kind::busy: {
          metrics->render_queue_busy.fetch_add(1, std::memory_order_relaxed);
          ApiResponse r = http::error_response(503, "render_busy", result.error().message);
          r.headers.emplace_back("Retry-After", std::to_string(kRenderRetryAfter_s));
          return respond(std::move(r));
        }
        case Kind::unavailable: return respond(http::error_response(503, "rendering_unavailable", result.error().message));
        case Kind::bad_request: return respond(bad_query(result.error().message));
        case Kind::failed: break;
      }
      respond(http::error_response(500, "render_failed", result.error().message));
    };
  }

  RenderServices s_;
};

}  // namespace

bool rendering_on(const RenderServices& services) { return services.render != nullptr && services.render->available(); }

std::string rendering_off_reason(const RenderServices& services) {
  if (services.render == nullptr) return "rendering off: this server was started without a renderer (--no-render)";
  return services.render->unavailable_reason();
}

ApiResponse rendering_unavailable(const RenderServices& services) {
  return http::error_response(503, "rendering_unavailable", rendering_off_reason(services));
}

void add_render_routes(http::Router& router, RenderServices services) {
  auto h = std::make_shared<RenderHandlers>(services);
  // Whoever may fetch a clip may see its pictures; a room's invite session may not (the room page shows the
  // live head, not pictures, and drawing costs the server's CPU). Only a PNG may be cached (for its clip id):
  // a 404, 503 or 400 must be asked again.
  const auto route = [&](auto fn) { return private_answers(signed_in(services.auth, bind_member(h, fn))); };
  router.add("GET", "/api/v1/clips/{id}/frame.png", "One frame of a cached clip as a PNG (front, side, mid or both views)",
             route(&RenderHandlers::frame));
  router.add("GET", "/api/v1/clips/{id}/sheet.png", "A cached clip's contact sheet: each phoneme's key frame in the mid view, labelled",
             route(&RenderHandlers::sheet));
}

}  // namespace fayin::api
