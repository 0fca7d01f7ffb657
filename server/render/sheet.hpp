#pragma once
// A clip's contact sheet, like the paper's Fig. 2 and Fig. 4: one column per phoneme segment at its key time
// (synth::TimedPhoneme::key_s, the target the segment moves towards), a label strip naming the segment on top
// ("zhī · zh · 0.15 s", sheet_label.hpp), then one panel per view, by default the midsagittal cutaway alone.
// Long clips wrap: at most kSheetColumns columns per row, each row a strip and its panels. A gutter of
// kSheetGutterPx pixels in kSheetGutterRgba parts the panels. The labels need a font (label_font.hpp); without
// one the strips are drawn empty, and the columns are in timeline order, which the clip's JSON names.
#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "render/request.hpp"
#include "stream/clip.hpp"

namespace fayin::render {

inline constexpr int kSheetCellWidth = 240;
inline constexpr int kSheetCellHeight = 180;
inline constexpr int kSheetColumns = 8;
inline constexpr int kSheetGutterPx = 2;
inline constexpr std::array<std::uint8_t, 4> kSheetGutterRgba = {0x44, 0x4c, 0x56, 0xff};
// The label strip above each column's panels: light, so that a printed report's sheet reads well, with dark text
// of kSheetLabelPixelHeight pixels per em, its baseline kSheetLabelBaselinePx below the strip's top.
inline constexpr int kSheetLabelHeight = 22;
inline constexpr int kSheetLabelPixelHeight = 14;
inline constexpr int kSheetLabelBaselinePx = 16;
inline constexpr int kSheetLabelMarginPx = 4;
inline constexpr std::array<std::uint8_t, 4> kSheetLabelRgba = {0xf2, 0xf4, 0xf7, 0xff};
inline constexpr std::array<std::uint8_t, 3> kSheetLabelTextRgb = {0x1f, 0x23, 0x28};
// The most segments a sheet shows, and views per segment: 8 rows of 8 columns of three views are 1938 x 4546
// pixels, 35 MB of RGBA.
inline constexpr std::size_t kMaxSheetCells = 64;
inline constexpr std::size_t kMaxSheetViews = 3;

// The panels of a sheet unless asked otherwise: the midsagittal cutaway.
inline constexpr std::array<View, 1> kDefaultSheetViews = {View::mid};

struct SheetCell {
  std::size_t segment = 0;  // index into the clip's timeline.phonemes
  std::size_t frame = 0;    // the clip frame nearest the segment's key time
  int column = 0;
  int row = 0;  // of label strips with their panels
};

struct SheetLayout {
  std::vector<View> views;       // each column's panels, top to bottom
  std::vector<SheetCell> cells;  // one per phoneme segment, in time order
  int width = 0;
  int height = 0;

  // Pixels from one row's label strip to the next's.
  int row_height() const { return kSheetLabelHeight + static_cast<int>(views.size()) * (kSheetCellHeight + kSheetGutterPx); }
  // Left edge of a cell's column, top of its label strip, top of its k-th panel.
  int cell_x(const SheetCell& c) const { return kSheetGutterPx + c.column * (kSheetCellWidth + kSheetGutterPx); }
  int label_y(const SheetCell& c) const { return kSheetGutterPx + c.row * row_height(); }
  int panel_y(const SheetCell& c, std::size_t k) const {
    return label_y(c) + kSheetLabelHeight + static_cast<int>(k) * (kSheetCellHeight + kSheetGutterPx);
  }
};

// Empty cells (and a 0 x 0 sheet) for a clip without phoneme segments.
SheetLayout sheet_layout(const stream::Clip& clip, std::span<const View> views = kDefaultSheetViews);

// A bad_request for a clip without phoneme segments or with more than kMaxSheetCells of them, or views that are
// not one to kMaxSheetViews of front, side and mid, each once.
std::optional<RenderError> check_sheet_request(const stream::Clip& clip, std::span<const View> views = kDefaultSheetViews);

// "mid,front" -> {mid, front}. Errors name the first bad entry: "'top' is not one of front, side, mid";
// "both" (two views in one panel), an empty entry, a repeated view and more than kMaxSheetViews are refused.
std::expected<std::vector<View>, std::string> parse_sheet_views(std::string_view list);

}  // namespace fayin::render
