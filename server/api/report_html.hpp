#pragma once
// The printable progress report of one child (GET /api/v1/children/{id}/report.html, docs/records.md): one HTML
// page that stands alone on paper (A4, print CSS, page breaks; no script, no request of its own): the child's
// details, the period of its records, the paper's §2 analysis (confusable pairs, fallible texts, syllables heard
// wrong by initial, final and tone), the weekly error rate as an inline SVG plot, the assignments with their
// plays, the child's spoken attempts (record and compare: how many, the newest listed with what was heard), and each assigned drill with
// its texts' contact sheets (kSheetTexts texts each) embedded as data: URIs. Labels in Chinese and English, as the pages show them.
// Everything from the store is escaped. Pure: no store, no rendering.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "records/analysis.hpp"
#include "records/records.hpp"

namespace fayin::api {

// Texts of a drill drawn in one contact sheet: more would make a sheet too wide to print.
inline constexpr std::size_t kSheetTexts = 4;
// Contact sheets of one report (the report asks the renderer for all of them at once, and its queue holds
// render::kMaxPendingRenders for every user of the server).
inline constexpr std::size_t kMaxReportSheets = 8;
// Rows of the pairs, texts and per-unit tables.
inline constexpr std::size_t kReportTableRows = 10;
// Spoken attempts listed (the newest; the rest are counted): a page's worth, since paper cannot play them.
inline constexpr std::size_t kReportAttemptRows = 20;

// The attempts a report lists, newest first: the first kReportAttemptRows of attempts by created_s, then id.
std::vector<records::SpokenAttempt> report_attempts(std::vector<records::SpokenAttempt> attempts);

// What a drill's contact sheets show: its distinct texts (an item's text, then the text it is paired with; distinct by
// their pinyin) in order, in consecutive groups of kSheetTexts, each group joined by spaces, the text of one clip and
// one sheet; none for a drill without texts. A text typed in Hanzi is given as typed ("知道 资道 zhi1"), so that the
// clip's syllables keep their characters and the sheet's labels read "知 zhī · zh · 0.27 s"
// (render/sheet_label.hpp); the front end reads them as it did when the item was saved. web/js/drills.js makes its
// thumbnails the same way, so that both find the same clips in the cache.
std::vector<std::string> drill_sheet_texts(const records::Drill& drill);

// The captions of drill_sheet_texts(drill), group by group: each text as a person reads it, parted by middle dots
// ("知道 zhī dào · 资道 zī dào · zhī"), as the drills page titles its thumbnails.
std::vector<std::string> drill_sheet_captions(const records::Drill& drill);

// A sheet of a report: the drill (its index in ChildData::drills) and the group of drill_sheet_texts(drill).
struct SheetChoice {
  std::size_t drill = 0;
  std::size_t group = 0;
  bool operator==(const SheetChoice&) const = default;
};

// The sheets a report draws, at most kMaxReportSheets: every drill's first, then every drill's second, and so
// on, so that each drill has a picture before any has two. sheet_texts[i] is drill_sheet_texts of drill i.
std::vector<SheetChoice> report_sheet_choices(const std::vector<std::vector<std::string>>& sheet_texts);

// A sheet's picture: PNG bytes, or why there is none ("rendering off: ...", "the renderer is busy").
struct SheetPicture {
  std::string png;
  std::string missing;
};

// Where a report's pictures are kept: (drill id, group of drill_sheet_texts(drill)).
using SheetKey = std::pair<std::int64_t, std::size_t>;

struct ProgressReport {
  records::ChildData data;                  // the child, its records, assignments and their drills
  records::Analysis analysis;               // of data.records
  std::map<SheetKey, SheetPicture> sheets;  // a sheet without an entry has no picture
  std::string pictures_off;                 // "" when pictures were drawn; else why none were (all drills)
  std::string printed_date;                 // "YYYY-MM-DD", the day it was made (UTC)
};

// The whole page, UTF-8.
std::string progress_report_html(const ProgressReport& report);

// The SVG of the weekly error rate (overall and by kind of error) over the weeks' dates; "" without weeks.
std::string weekly_trend_svg(const std::vector<records::Week>& weeks);

}  // namespace fayin::api
