#include "render/sheet.hpp"

#include <fmt/format.h>
#include <algorithm>

#include "render/posed_head.hpp"

namespace fayin::render {

SheetLayout sheet_layout(const stream::Clip& clip) {
  SheetLayout layout;
  const std::vector<synth::TimedPhoneme>& segments = clip.timeline.phonemes;
  if (segments.empty()) return layout;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const int index = static_cast<int>(i);
    layout.cells.push_back({i, frame_at(clip, segments[i].key_s), index % kSheetColumns, index / kSheetColumns});
  }
  const int columns = std::min(static_cast<int>(segments.size()), kSheetColumns);
  const int rows = (static_cast<int>(segments.size()) + kSheetColumns - 1) / kSheetColumns;
  layout.width = kSheetGutterPx + columns * (kSheetCellWidth + kSheetGutterPx);
  layout.height = kSheetGutterPx + rows * 2 * (kSheetCellHeight + kSheetGutterPx);
  return layout;
}

std::optional<RenderError> check_sheet_request(const stream::Clip& clip) {
  const std::size_t segments = clip.timeline.phonemes.size();
  if (segments == 0) return RenderError{RenderError::Kind::bad_request, "sheet: clip " + clip.id + " has no phoneme segments"};
  if (segments > kMaxSheetCells)
    return RenderError{RenderError::Kind::bad_request,
                       fmt::format("sheet: clip {} has {} phoneme segments, a sheet shows at most {}", clip.id, segments, kMaxSheetCells)};
  if (clip.frames.empty()) return RenderError{RenderError::Kind::bad_request, "clip " + clip.id + " has no frames"};
  return std::nullopt;
}

}  // namespace fayin::render
