#include "render/request.hpp"

#include <fmt/format.h>

#include "stream/clip.hpp"

namespace fayin::render {

std::optional<View> parse_view(std::string_view name) {
  if (name == "front") return View::front;
  if (name == "side") return View::side;
  if (name == "mid") return View::mid;
  if (name == "both") return View::both;
  return std::nullopt;
}

std::string_view view_name(View view) {
  switch (view) {
    case View::front: return "front";
    case View::side: return "side";
    case View::mid: return "mid";
    case View::both: return "both";
  }
  return "both";
}

std::optional<RenderError> check_frame_request(const stream::Clip& clip, double t_s, int width, int height) {
  const double duration_s = clip.timeline.duration_s;
  // Written so that NaN fails too.
  if (!(t_s >= 0.0 && t_s <= duration_s))
    return RenderError{RenderError::Kind::bad_request, fmt::format("t: {} s is outside clip {} (0 to {} s)", t_s, clip.id, duration_s)};
  for (const auto& [field, side] : {std::pair{"width", width}, std::pair{"height", height}})
    if (side < kMinImageSide || side > kMaxImageSide)
      return RenderError{RenderError::Kind::bad_request,
                         fmt::format("{}: {} pixels is not in [{}, {}]", field, side, kMinImageSide, kMaxImageSide)};
  if (clip.frames.empty()) return RenderError{RenderError::Kind::bad_request, "clip " + clip.id + " has no frames"};
  return std::nullopt;
}

}  // namespace fayin::render
