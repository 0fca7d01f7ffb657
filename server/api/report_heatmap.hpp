#pragma once
// A confusion matrix of the paper's §2 analysis as the printable report draws it (api/report_html.cpp): an HTML table,
// rows the target unit, columns what was heard, the diagonal (heard right) grey and every confusion shaded by its
// count on the records page's scale (web/js/ui/heatmap.js): doubling steps 1, 2, 3-4, 5-8, 9-16, 17 and more, the
// same count the same shade everywhere, each non-zero cell with its number, and a legend of the steps it uses. No
// script: it prints as it is. Cells carry data-target, data-produced and data-count, as the page's do.
#include <string>
#include <string_view>

#include "records/analysis.hpp"

namespace fayin::api {

// Steps of the scale; a count's step is min(kHeatLevels - 1, ceil(log2 count)).
inline constexpr int kHeatLevels = 6;
int heat_level(int count);

// The table of c with caption_html (page words, not escaped) above it and the legend below; "" when c has no labels.
std::string heatmap_html(const records::Confusion& c, std::string_view caption_html);

// The report's style rules for the tables heatmap_html() makes.
extern const std::string_view kHeatmapStyle;

}  // namespace fayin::api
