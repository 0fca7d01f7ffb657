#include "api/report_heatmap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "report/svg.hpp"

namespace fayin::api {
namespace {

std::string esc(std::string_view s) { return report::xml_escape(s); }

// The counts a step stands for, as the legend prints them.
std::string level_range(int level) {
  if (level == 0) return "1";
  if (level == 1) return "2";
  const int low = (1 << (level - 1)) + 1;
  return level == kHeatLevels - 1 ? fmt::format("≥{}", low) : fmt::format("{}–{}", low, 1 << level);
}

std::string cell(std::string_view target, std::string_view produced, int count, bool diagonal) {
  const std::string data = fmt::format(R"(data-target="{}" data-produced="{}" data-count="{}")", esc(target), esc(produced), count);
  if (count == 0) return fmt::format("<td {}></td>", data);
  if (diagonal) return fmt::format(R"(<td class="heat-right" {}>{}</td>)", data, count);
  return fmt::format(R"(<td class="heat-l{}" {}>{}</td>)", heat_level(count), data, count);
}

}  // namespace

int heat_level(int count) {
  if (count <= 1) return 0;
  return std::min(kHeatLevels - 1, static_cast<int>(std::ceil(std::log2(static_cast<double>(count)))));
}

std::string heatmap_html(const records::Confusion& c, std::string_view caption_html) {
  if (c.labels.empty()) return "";
  std::string out =
      fmt::format(R"(<figure class="heatmap"><figcaption>{}</figcaption><table class="heat"><thead><tr><th></th>)", caption_html);
  for (const std::string& label : c.labels) out += fmt::format(R"(<th lang="zh-Latn-pinyin">{}</th>)", esc(label));
  out += "</tr></thead><tbody>";
  int top = -1;
  for (std::size_t r = 0; r < c.labels.size(); ++r) {
    out += fmt::format(R"(<tr><th lang="zh-Latn-pinyin">{}</th>)", esc(c.labels[r]));
    for (std::size_t col = 0; col < c.labels.size(); ++col) {
      const int n = r < c.counts.size() && col < c.counts[r].size() ? c.counts[r][col] : 0;
      if (n > 0 && r != col) top = std::max(top, heat_level(n));
      out += cell(c.labels[r], c.labels[col], n, r == col);
    }
    out += "</tr>";
  }
  out +=
      R"(</tbody></table><p class="heat-legend"><span class="heat-swatch heat-right"></span> <span lang="zh-CN">听对</span> <span lang="en" class="en">heard right</span> · <span lang="zh-CN">听错</span> <span lang="en" class="en">heard wrong</span>)";
  for (int level = 0; level <= top; ++level)
    out += fmt::format(R"( <span class="heat-swatch heat-l{}"></span> {})", level, level_range(level));
  return out + "</p></figure>";
}

// The colours of web/css/records.css (.fy-heat-l0 to .fy-heat-l5, white text from l3 on).
const std::string_view kHeatmapStyle = R"(
.heatmaps { display: flex; flex-wrap: wrap; gap: 4mm; align-items: flex-start; }
figure.heatmap { break-inside: avoid; }
table.heat { width: auto; border-collapse: collapse; font-variant-numeric: tabular-nums; }
table.heat th, table.heat td { border: 0.2mm solid #bbb; min-width: 6.5mm; height: 6.5mm; padding: 0 1mm; text-align: center; font-size: 9pt; }
table.heat th { background: #f1f3f6; }
.heat-right { background: #d9dde3; }
.heat-l0 { background: #ffe3c2; } .heat-l1 { background: #ffc285; } .heat-l2 { background: #ff9a4d; }
.heat-l3 { background: #e8632b; color: #fff; } .heat-l4 { background: #c23b16; color: #fff; } .heat-l5 { background: #8f1d0a; color: #fff; }
td[class^="heat-l"] { font-weight: bold; }
.heat-legend { font-size: 8.5pt; color: #444; margin: 1mm 0 0; }
.heat-swatch { display: inline-block; width: 3mm; height: 3mm; border: 0.2mm solid #999; vertical-align: middle; }
)";

}  // namespace fayin::api
