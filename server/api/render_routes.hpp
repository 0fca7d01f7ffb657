#pragma once
// PNG snapshots of cached clips, drawn on the server (render/render_service.hpp, docs/render.md):
//   GET /api/v1/clips/{id}/frame.png?t=SECONDS&view=front|side|both[&width=&height=]  one frame (default 640 x 480)
//   GET /api/v1/clips/{id}/sheet.png                                                   the clip's contact sheet
// for any signed-in user who may fetch clips. A bad query answers 400 naming the parameter; a clip not in the cache
// 404; a full render queue 503 with Retry-After; a server that cannot draw 503 rendering_unavailable (its reason
// as the detail). A clip's id hashes everything that made it, so its pictures are cached by the browser
// (private: they are behind sign-in). No Beast, no EGL.
#include "api/auth_routes.hpp"
#include "http/metrics.hpp"
#include "http/router.hpp"
#include "render/request.hpp"
#include "stream/clip_cache.hpp"
#include "stream/clip_maker.hpp"

namespace fayin::render {
class RenderService;
}

namespace fayin::api {

// How long a client waits before asking a full render queue again (Retry-After, seconds).
inline constexpr int kRenderRetryAfter_s = 1;
// A clip's PNGs do not change for its id while the renderer stays the same; a day bounds how long an upgraded
// server's pictures take to reach a browser.
inline constexpr std::string_view kPictureCacheControl = "private, max-age=86400";

struct RenderServices {
  AuthServices auth;
  stream::ClipMaker& maker;  // the report's contact sheets make their clips (api/report_routes.hpp)
  stream::ClipCache& cache;
  http::Metrics& metrics;
  render::RenderService* render = nullptr;  // null or unavailable: pictures answer 503, reports say they are off
};

void add_render_routes(http::Router& router, RenderServices services);

// The 503 of a server that cannot draw: rendering_unavailable with the renderer's reason.
http::ApiResponse rendering_unavailable(const RenderServices& services);

// Whether pictures can be drawn now (a renderer that is available), and if not, why not ("rendering off: ...").
bool rendering_on(const RenderServices& services);
std::string rendering_off_reason(const RenderServices& services);

}  // namespace fayin::api
