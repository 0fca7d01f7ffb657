#pragma once
// A clip's contact sheet, like the paper's Fig. 2 and Fig. 4: one column per phoneme segment at its key time
// (synth::TimedPhoneme::key_s, the target the segment moves towards), its front view above its side view.
// Long clips wrap: at most kSheetColumns columns per row, each row a pair of front and side cells. A gutter of
// kSheetGutterPx pixels in kSheetGutterRgba parts the cells. No labels (no font dependency); the columns are
// in timeline order, which docs/render.md says.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "render/request.hpp"
#include "stream/clip.hpp"

namespace fayin::render {

inline constexpr int kSheetCellWidth = 240;
inline constexpr int kSheetCellHeight = 180;
inline constexpr int kSheetColumns = 8;
inline constexpr int kSheetGutterPx = 2;
inline constexpr std::array<std::uint8_t, 4> kSheetGutterRgba = {0x44, 0x4c, 0x56, 0xff};
// The most segments a sheet shows (8 rows of 8: 1938 x 2914 pixels, 22 MB of RGBA).
inline constexpr std::size_t kMaxSheetCells = 64;

struct SheetCell {
  std::size_t segment = 0;  // index into the clip's timeline.phonemes
  std::size_t frame = 0;    // the clip frame nearest the segment's key time
  int column = 0;
  int row = 0;  // of cell pairs: the front cell's top is row * pair height
};

struct SheetLayout {
  std::vector<SheetCell> cells;  // one per phoneme segment, in time order
  int width = 0;
  int height = 0;

  // Top-left pixel of a cell's front view (the side view is one cell height plus a gutter below it).
  int cell_x(const SheetCell& c) const { return kSheetGutterPx + c.column * (kSheetCellWidth + kSheetGutterPx); }
  int cell_y(const SheetCell& c) const { return kSheetGutterPx + c.row * 2 * (kSheetCellHeight + kSheetGutterPx); }
};

// Empty cells (and a 0 x 0 sheet) for a clip without phoneme segments.
SheetLayout sheet_layout(const stream::Clip& clip);

// A bad_request for a clip without phoneme segments or with more than kMaxSheetCells of them.
std::optional<RenderError> check_sheet_request(const stream::Clip& clip);

}  // namespace fayin::render
