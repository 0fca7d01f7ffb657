#pragma once
// The printable progress report of one child (GET /api/v1/children/{id}/report.html, docs/records.md): one HTML
// page that stands alone on paper (A4, print CSS, page breaks; no script, no request of its own): the child's
// details, the period of its records, the paper's §2 analysis (confusable pairs, fallible texts, syllables heard
// wrong by initial, final and tone), the weekly error rate as an inline SVG plot, the assignments with their
// plays, and each assigned drill with its texts' contact sheet embedded as a data: URI. Labels in Chinese and
// English, as the pages show them. Everything from the store is escaped. Pure: no store, no rendering.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "records/analysis.hpp"
#include "records/records.hpp"

namespace fayin::api {

// Texts of a drill drawn in its contact sheet: more would make a sheet too wide to print.
inline constexpr std::size_t kSheetTexts = 4;
// Drills of one report that get a contact sheet (the report asks the renderer for all of them at once, and its
// queue holds render::kMaxPendingRenders).
inline constexpr std::size_t kMaxReportSheets = 8;
// Rows of the pairs, texts and per-unit tables.
inline constexpr std::size_t kReportTableRows = 10;

// What a drill's contact sheet shows: its first kSheetTexts distinct texts (an item's text, then the text it is
// paired with) in order, joined by spaces, the text of one clip. web/js/drills.js makes its thumbnails the same
// way, so that both find the same clip in the cache.
std::string drill_sheet_text(const records::Drill& drill);

// A drill's picture: PNG bytes, or why there is none ("rendering off: ...", "the renderer is busy").
struct SheetPicture {
  std::string png;
  std::string missing;
};

struct ProgressReport {
  records::ChildData data;                      // the child, its records, assignments and their drills
  records::Analysis analysis;                   // of data.records
  std::map<std::int64_t, SheetPicture> sheets;  // by drill id; a drill without an entry has no picture
  std::string pictures_off;                     // "" when pictures were drawn; else why none were (all drills)
  std::string printed_date;                     // "YYYY-MM-DD", the day it was made (UTC)
};

// The whole page, UTF-8.
std::string progress_report_html(const ProgressReport& report);

// The SVG of the weekly error rate (overall and by kind of error) over the weeks' dates; "" without weeks.
std::string weekly_trend_svg(const std::vector<records::Week>& weeks);

}  // namespace fayin::api
