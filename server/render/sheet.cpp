#include "render/sheet.hpp"

#include <fmt/format.h>
#include <algorithm>

#include "render/posed_head.hpp"

namespace fayin::render {
namespace {

std::optional<std::string> check_views(std::span<const View> views) {
  if (views.empty()) return "no views";
  if (views.size() > kMaxSheetViews) return fmt::format("{} views, a sheet shows at most {}", views.size(), kMaxSheetViews);
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (views[i] == View::both) return std::string("'both' is not one of front, side, mid (list them: front,side)");
    if (std::find(views.begin(), views.begin() + static_cast<std::ptrdiff_t>(i), views[i]) !=
        views.begin() + static_cast<std::ptrdiff_t>(i))
      return fmt::format("'{}' is listed twice", view_name(views[i]));
  }
  return std::nullopt;
}

}  // namespace

SheetLayout sheet_layout(const stream::Clip& clip, std::span<const View> views) {
  SheetLayout layout;
  layout.views.assign(views.begin(), views.end());
  const std::vector<synth::TimedPhoneme>& segments = clip.timeline.phonemes;
  if (segments.empty()) return layout;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const int index = static_cast<int>(i);
    layout.cells.push_back({i, frame_at(clip, segments[i].key_s), index % kSheetColumns, index / kSheetColumns});
  }
  const int columns = std::min(static_cast<int>(segments.size()), kSheetColumns);
  const int rows = (static_cast<int>(segments.size()) + kSheetColumns - 1) / kSheetColumns;
  layout.width = kSheetGutterPx + columns * (kSheetCellWidth + kSheetGutterPx);
  layout.height = kSheetGutterPx + rows * layout.row_height();
  return layout;
}

std::optional<RenderError> check_sheet_request(const stream::Clip& clip, std::span<const View> views) {
  if (auto bad = check_views(views)) return RenderError{RenderError::Kind::bad_request, "sheet views: " + *bad};
  const std::size_t segments = clip.timeline.phonemes.size();
  if (segments == 0) return RenderError{RenderError::Kind::bad_request, "sheet: clip " + clip.id + " has no phoneme segments"};
  if (segments > kMaxSheetCells)
    return RenderError{RenderError::Kind::bad_request,
                       fmt::format("sheet: clip {} has {} phoneme segments, a sheet shows at most {}", clip.id, segments, kMaxSheetCells)};
  if (clip.frames.empty()) return RenderError{RenderError::Kind::bad_request, "clip " + clip.id + " has no frames"};
  return std::nullopt;
}

std::expected<std::vector<View>, std::string> parse_sheet_views(std::string_view list) {
  std::vector<View> views;
  for (std::size_t start = 0;;) {
    const std::size_t comma = list.find(',', start);
    const std::string_view name = list.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const std::optional<View> view = parse_view(name);
    if (!view) return std::unexpected(fmt::format("'{}' is not one of front, side, mid", name.substr(0, 32)));
    views.push_back(*view);
    if (views.size() > kMaxSheetViews) break;  // check_views names it
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (auto bad = check_views(views)) return std::unexpected(*bad);
  return views;
}

}  // namespace fayin::render
