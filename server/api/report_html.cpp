#include "api/report_html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "api/report_heatmap.hpp"

#include "api/base64.hpp"
#include "report/svg.hpp"
#include "text/hanzi.hpp"
#include "text/tone_marks.hpp"
#include "text/utf8.hpp"

namespace fayin::api {
namespace {

std::string esc(std::string_view s) { return report::xml_escape(s); }

// A label in both languages (the page's own words, never data: not escaped).
std::string bi(std::string_view zh, std::string_view en) {
  return fmt::format(R"(<span lang="zh-CN">{}</span> <span lang="en" class="en">{}</span>)", zh, en);
}

// A stored tone-numbered text as a person reads it, marked as such for screen readers and fonts: tone marks, after
// the text as typed when it had Hanzi, else after a library word's Hanzi (text/tone_marks.hpp).
std::string pinyin(std::string_view text, std::string_view hanzi = "") {
  return fmt::format(R"(<span lang="zh-Latn-pinyin">{}</span>)", esc(text::readable_text(text, hanzi)));
}

std::string percent(double fraction) { return fmt::format("{:.0f} %", fraction * 100.0); }

std::string hearing_label(records::Hearing h) {
  switch (h) {
    case records::Hearing::none: return bi("无助听设备", "no hearing device");
    case records::Hearing::hearing_aid: return bi("助听器", "hearing aid");
    case records::Hearing::cochlear_implant: return bi("人工耳蜗", "cochlear implant");
    case records::Hearing::bimodal: return bi("双模式（助听器 + 人工耳蜗）", "bimodal (aid + implant)");
  }
  return "";
}

std::string consent_label(std::string_view given_by) {
  if (given_by == "parent") return bi("父母", "parent");
  if (given_by == "guardian") return bi("监护人", "guardian");
  return esc(given_by);
}

std::string source_label(std::string_view source) {
  if (source == "hand") return bi("手动", "by hand");
  if (source == "library") return bi("来自练习库", "from the library");
  if (source == "proposed") return bi("系统建议", "proposed");
  return esc(source);
}

// The error kinds of the trend plot, with the pages' names, a colour and a dash pattern (the plot must read in
// grey on a black-and-white printer too).
struct Series {
  std::string_view kind;  // "" for all errors
  std::string_view zh, en;
  std::string_view colour, dash;
};
constexpr std::array<Series, 5> kSeries = {{{"", "全部错误", "all errors", "#1f4e79", ""},
                                            {"retroflex", "翘舌", "retroflex", "#c0392b", "6 3"},
                                            {"initial", "声母", "initial", "#7d3c98", "2 3"},
                                            {"final", "韵母", "final", "#1e8449", "8 3 2 3"},
                                            {"tone", "声调", "tone", "#b9770e", "1 2"}}};

// Days since 1970-01-01 of a civil date (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

// The Monday of an ISO week "2026-W50" in days since 1970-01-01 (week 1 holds 4 January); nullopt when malformed.
std::optional<std::int64_t> iso_week_monday(std::string_view week) {
  if (week.size() != 8 || week[4] != '-' || week[5] != 'W') return std::nullopt;
  int year = 0, number = 0;
  for (char c : week.substr(0, 4)) {
    if (c < '0' || c > '9') return std::nullopt;
    year = year * 10 + (c - '0');
  }
  for (char c : week.substr(6)) {
    if (c < '0' || c > '9') return std::nullopt;
    number = number * 10 + (c - '0');
  }
  if (number < 1 || number > 53) return std::nullopt;
  const std::int64_t jan4 = days_from_civil(year, 1, 4);
  const std::int64_t weekday = ((jan4 + 3) % 7 + 7) % 7;  // Monday 0 (1970-01-01 was a Thursday)
  return jan4 - weekday + 7 * (number - 1);
}

// Rows of one confusion matrix with a syllable heard wrong: the unit, its syllables, how many were heard wrong
// and what it was heard as most often. By heard-wrong count, then rate.
struct UnitRow {
  std::string unit;
  int syllables = 0;
  int wrong = 0;
  std::string heard_as;  // the most frequent wrong unit
  int heard_as_count = 0;
};

std::vector<UnitRow> unit_rows(const records::Confusion& c) {
  std::vector<UnitRow> rows;
  for (std::size_t r = 0; r < c.labels.size() && r < c.counts.size(); ++r) {
    UnitRow row{c.labels[r], 0, 0, "", 0};
    for (std::size_t col = 0; col < c.counts[r].size(); ++col) {
      const int n = c.counts[r][col];
      row.syllables += n;
      if (col == r) continue;
      row.wrong += n;
      if (n > row.heard_as_count) {
        row.heard_as_count = n;
        row.heard_as = col < c.labels.size() ? c.labels[col] : "";
      }
    }
    if (row.wrong > 0) rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const UnitRow& a, const UnitRow& b) {
    if (a.wrong != b.wrong) return a.wrong > b.wrong;
    return static_cast<double>(a.wrong) / a.syllables > static_cast<double>(b.wrong) / b.syllables;
  });
  if (rows.size() > kReportTableRows) rows.resize(kReportTableRows);
  return rows;
}

std::string unit_table(std::string_view zh, std::string_view en, const records::Confusion& c) {
  const std::vector<UnitRow> rows = unit_rows(c);
  std::string out = fmt::format(R"(<div class="unit-table"><h4>{}</h4>)", bi(zh, en));
  if (rows.empty()) return out + fmt::format(R"(<p class="note">{}</p></div>)", bi("没有听错的。", "None heard wrong."));
  out += fmt::format("<table><thead><tr><th>{}</th><th>{}</th><th>{}</th><th>{}</th></tr></thead><tbody>", bi(zh, en),
                     bi("音节", "Syllables"), bi("听错", "Heard wrong"), bi("最常听成", "Most often heard as"));
  for (const UnitRow& r : rows)
    out += fmt::format(R"(<tr><td class="unit">{}</td><td class="num">{}</td><td class="num">{} ({})</td><td>{} ({})</td></tr>)",
                       pinyin(r.unit), r.syllables, r.wrong, percent(static_cast<double>(r.wrong) / r.syllables), pinyin(r.heard_as),
                       r.heard_as_count);
  return out + "</tbody></table></div>";
}

std::string details_section(const records::ChildData& d, const std::string& printed_date) {
  const records::Child& c = d.child;
  const std::string period = d.records.empty() ? bi("还没有记录", "no records yet")
                                               : fmt::format("{} – {} ({} {})", esc(d.records.front().date), esc(d.records.back().date),
                                                             d.records.size(), bi("条记录", "records"));
  std::string out = R"(<section class="details"><dl>)";
  out += fmt::format("<dt>{}</dt><dd class=\"pseudonym\">{}</dd>", bi("化名", "Pseudonym"), esc(c.pseudonym));
  out += fmt::format("<dt>{}</dt><dd>{}</dd>", bi("出生年份", "Birth year"), c.birth_year);
  out += fmt::format("<dt>{}</dt><dd>{}</dd>", bi("听力", "Hearing"), hearing_label(c.hearing));
  out += fmt::format("<dt>{}</dt><dd>{}, {}</dd>", bi("同意", "Consent"), consent_label(c.consent.given_by), esc(c.consent.date));
  out += fmt::format("<dt>{}</dt><dd class=\"notes\">{}</dd>", bi("备注", "Notes"), c.notes.empty() ? "–" : esc(c.notes));
  out += fmt::format("<dt>{}</dt><dd>{}</dd>", bi("时期", "Period"), period);
  out += fmt::format("<dt>{}</dt><dd>{}</dd>", bi("打印日期", "Printed"), esc(printed_date));
  return out + "</dl></section>";
}

// A titled table of the first kReportTableRows items, row(item) giving each <tr>; the note when there are none.
template <typename T, typename Row>
std::string capped_table(std::string_view css_class, const std::string& heading, const std::string& empty_note,
                         const std::array<std::string, 4>& headers, const std::vector<T>& items, Row&& row) {
  std::string out = fmt::format("<h3>{}</h3>", heading);
  if (items.empty()) return out + fmt::format(R"(<p class="note">{}</p>)", empty_note);
  out += fmt::format(R"(<table class="{}"><thead><tr>)", css_class);
  for (const std::string& h : headers) out += fmt::format("<th>{}</th>", h);
  out += "</tr></thead><tbody>";
  for (std::size_t i = 0; i < items.size() && i < kReportTableRows; ++i) out += row(items[i]);
  return out + "</tbody></table>";
}

std::string analysis_section(const records::Analysis& a) {
  std::string out = fmt::format(R"(<section class="analysis"><h2>{}</h2>)", bi("错误分析", "Analysis of the errors"));
  if (a.attempts == 0)
    return out + fmt::format(R"(<p class="note">{}</p></section>)",
                             bi("还没有记录：第一条错误记录之后才有分析。",
                                "No attempts recorded yet: the analysis appears with the first error record."));
  out += fmt::format(R"(<p class="summary">{}: {} · {}: {} ({})</p>)", bi("尝试", "Attempts"), a.attempts, bi("有错误", "with errors"),
                     a.errors, percent(static_cast<double>(a.errors) / a.attempts));
  // The records page's heatmaps (web/js/ui/heatmap.js), on paper: target against heard, by initial, final and tone.
  out += fmt::format(R"(<h3>{}</h3><div class="heatmaps">)",
                     bi("混淆矩阵（行：目标，列：听到的）", "Confusion (rows: target, columns: heard)"));
  out += heatmap_html(a.initials, bi("声母", "Initials"));
  out += heatmap_html(a.finals, bi("韵母", "Finals"));
  out += heatmap_html(a.tones, bi("声调", "Tones"));
  out += "</div>";

  out +=
      capped_table("pairs", bi("易混淆的对", "Confusable pairs"), bi("没有互相混淆的音节。", "No two texts were confused with each other."),
                   {bi("对", "Pair"), bi("a 听成 b", "a heard as b"), bi("b 听成 a", "b heard as a"), bi("合计", "In all")},
                   a.confusable_pairs, [](const records::PairCount& p) {
                     return fmt::format(R"(<tr><td>{} / {}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td></tr>)",
                                        pinyin(p.a, p.a_hanzi), pinyin(p.b, p.b_hanzi), p.a_heard_as_b, p.b_heard_as_a, p.count);
                   });
  out += capped_table("texts", bi("易错音节", "Fallible texts"), bi("没有听错的音节。", "No text was heard wrong."),
                      {bi("音节", "Text"), bi("尝试", "Attempts"), bi("错误", "Errors"), bi("错误率", "Error rate")}, a.fallible_texts,
                      [](const records::TextRate& t) {
                        return fmt::format(R"(<tr><td>{}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td></tr>)",
                                           pinyin(t.text, t.hanzi), t.attempts, t.errors, percent(t.rate));
                      });

  out += fmt::format(R"(<h3>{}</h3><div class="units">)",
                     bi("按声母、韵母、声调听错的音节", "Syllables heard wrong by initial, final and tone"));
  out += unit_table("声母", "Initial", a.initials);
  out += unit_table("韵母", "Final", a.finals);
  out += unit_table("声调", "Tone", a.tones);
  return out + "</div></section>";
}

std::string trend_section(const records::Analysis& a) {
  std::string out = fmt::format(R"(<section class="trend"><h2>{}</h2>)", bi("每周错误率", "Error rate per week"));
  if (a.weeks.empty()) return out + fmt::format(R"(<p class="note">{}</p></section>)", bi("还没有记录。", "No attempts recorded yet."));
  out += weekly_trend_svg(a.weeks);
  out += fmt::format("<table class=\"weeks\"><thead><tr><th>{}</th><th>{}</th><th>{}</th>", bi("周", "Week"), bi("尝试", "Attempts"),
                     bi("错误", "Errors"));
  for (const Series& s : kSeries)
    if (!s.kind.empty()) out += fmt::format("<th>{}</th>", bi(s.zh, s.en));
  out += "</tr></thead><tbody>";
  for (const records::Week& w : a.weeks) {
    out += fmt::format(R"(<tr><td>{}</td><td class="num">{}</td><td class="num">{} ({})</td>)", esc(w.week), w.attempts, w.errors,
                       percent(w.attempts > 0 ? static_cast<double>(w.errors) / w.attempts : 0.0));
    for (const Series& s : kSeries) {
      if (s.kind.empty()) continue;
      const auto it = w.by_kind.find(std::string(s.kind));
      out += fmt::format(R"(<td class="num">{}</td>)", it == w.by_kind.end() ? 0 : it->second);
    }
    out += "</tr>";
  }
  return out + "</tbody></table></section>";
}

std::string assignments_section(const records::ChildData& d) {
  std::string out = fmt::format(R"(<section class="assignments"><h2>{}</h2>)", bi("作业", "Assignments"));
  if (d.assignments.empty()) return out + fmt::format(R"(<p class="note">{}</p></section>)", bi("还没有作业。", "No assignments yet."));
  out += fmt::format("<table><thead><tr><th>{}</th><th>{}</th><th>{}</th><th>{}</th><th>{}</th></tr></thead><tbody>", bi("练习", "Drill"),
                     bi("截止日期", "Due date"), bi("播放次数", "Plays"), bi("已播放的项目", "Items played"), bi("完成", "Completed"));
  for (const records::Assignment& a : d.assignments) {
    const double done = a.item_count > 0 ? static_cast<double>(a.items_played) / a.item_count : 0.0;
    out += fmt::format(
        R"(<tr><td>{}</td><td>{}</td><td class="num">{}</td><td><span class="bar" role="img" aria-label="{} / {}"><span style="width:{:.0f}%"></span></span> {} / {}</td><td>{}</td></tr>)",
        esc(a.drill_name), esc(a.due_date), a.plays, a.items_played, a.item_count, std::clamp(done, 0.0, 1.0) * 100.0, a.items_played,
        a.item_count, a.completed_s > 0 ? records::utc_date(a.completed_s) : bi("未完成", "not yet"));
  }
  return out + "</tbody></table></section>";
}

// The child's spoken attempts: how many, how many an error record was made of, and the newest kReportAttemptRows
// with their text, length and what the teacher heard (the record made of it), or that nobody has listened yet.
std::string attempts_section(const records::ChildData& d) {
  std::string out = fmt::format(R"(<section class="attempts"><h2>{}</h2>)", bi("孩子的录音", "Spoken attempts"));
  if (d.attempts.empty())
    return out + fmt::format(R"(<p class="note">{}</p></section>)",
                             bi("孩子还没有在练习中录音。", "The child has not recorded itself in a drill yet."));
  const auto reviewed =
      std::count_if(d.attempts.begin(), d.attempts.end(), [](const records::SpokenAttempt& a) { return a.record_id != 0; });
  out += fmt::format(R"(<p class="attempt-count">{} {}, {} {}</p>)", d.attempts.size(), bi("条录音", "spoken attempts"), reviewed,
                     bi("条已成为错误记录", "made into error records"));
  const std::vector<records::SpokenAttempt> shown = report_attempts(d.attempts);
  out += fmt::format("<table><thead><tr><th>{}</th><th>{}</th><th>{}</th><th>{}</th></tr></thead><tbody>", bi("日期", "Date"),
                     bi("目标", "Target"), bi("时长", "Length"), bi("听到的", "Heard as"));
  for (const records::SpokenAttempt& a : shown) {
    const auto made = std::find_if(d.records.begin(), d.records.end(), [&](const records::ErrorRecord& r) { return r.id == a.record_id; });
    const std::string heard = made == d.records.end() ? bi("未听", "not reviewed yet") : pinyin(made->produced, made->produced_hanzi);
    out += fmt::format(R"(<tr><td>{}</td><td>{}</td><td class="num">{:.1f} s</td><td>{}</td></tr>)", records::utc_date(a.created_s),
                       pinyin(a.text, a.hanzi), a.duration_ms / 1000.0, heard);
  }
  out += "</tbody></table>";
  if (shown.size() < d.attempts.size())
    out += fmt::format(R"(<p class="note">{}</p>)",
                       bi(fmt::format("只列出最新的 {} 条。", shown.size()), fmt::format("Only the newest {} are listed.", shown.size())));
  return out + "</section>";
}

// A drill's contact sheets, groups = drill_sheet_texts(drill), in that order, each captioned with its texts, or saying which texts
// have no picture and why. Of several, each caption and note is numbered ("2 / 3").
std::string drill_sheets(const ProgressReport& r, const records::Drill& drill, const std::vector<std::string>& groups) {
  const std::vector<std::string> captions = drill_sheet_captions(drill);
  // In pinyin alone, or with characters (typed, or a library word's).
  const auto caption = [](const std::string& c) {
    const auto code_points = text::decode_utf8(c);
    const bool hanzi = code_points && std::ranges::any_of(*code_points, text::is_hanzi, &text::CodePoint::value);
    return fmt::format(R"(<span lang="{}">{}</span>)", hanzi ? "zh" : "zh-Latn-pinyin", esc(c));
  };
  std::string out;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const std::string number = groups.size() > 1 ? fmt::format("{} / {} · ", g + 1, groups.size()) : "";
    const auto it = r.sheets.find({drill.id, g});
    if (it != r.sheets.end() && !it->second.png.empty()) {
      out += fmt::format(R"(<figure><img class="sheet" src="data:image/png;base64,{}" alt="{}"><figcaption>{}{}</figcaption></figure>)",
                         base64(it->second.png), esc(captions[g]), number, caption(captions[g]));
      continue;
    }
    const std::string which = groups.size() > 1 ? " " + number + caption(captions[g]) : "";
    out += fmt::format(R"(<p class="note picture-missing">{}{} ({})</p>)", bi("没有图片", "No picture"), which,
                       esc(it == r.sheets.end() ? std::string("not drawn") : it->second.missing));
  }
  return out;
}

std::string drills_section(const ProgressReport& r) {
  const records::ChildData& d = r.data;
  std::string out = fmt::format(R"(<section class="drills"><h2>{}</h2>)", bi("练习", "Drills"));
  if (d.drills.empty()) return out + fmt::format(R"(<p class="note">{}</p></section>)", bi("没有布置练习。", "No drill assigned."));
  if (!r.pictures_off.empty())
    out += fmt::format(R"(<p class="note pictures-off">{} ({})</p>)",
                       bi("图片不可用：服务器不能绘图。", "Pictures unavailable: this server cannot draw them."), esc(r.pictures_off));
  else
    out += fmt::format(R"(<p class="note">{}</p>)", bi("每张图：每个音素的关键帧，头部正中剖面，右上角为舌腭接触。",
                                                       "Each picture: the key frame of every phoneme in the midsagittal cutaway "
                                                       "(the head cut down the middle), the tongue's contact with the palate "
                                                       "in its corner."));
  for (const records::Drill& drill : d.drills) {
    const std::vector<std::string> groups = drill_sheet_texts(drill);
    out += fmt::format(R"(<article class="{}"><h3>{}</h3><p class="note">{} · {} {}</p><ol class="items">)",
                       groups.size() > 1 ? "drill sheets" : "drill", esc(drill.name), source_label(drill.source), drill.items.size(),
                       bi("项", "items"));
    for (const records::DrillItem& item : drill.items) {
      out += "<li>" + pinyin(item.text, item.hanzi);
      if (!item.pair_with.empty()) out += " / " + pinyin(item.pair_with, item.pair_hanzi);
      out += fmt::format(" × {}</li>", item.repetitions);
    }
    out += "</ol>";
    if (r.pictures_off.empty()) out += drill_sheets(r, drill, groups);
    out += "</article>";
  }
  return out + "</section>";
}

// A4 portrait with 15 mm margins; sections do not split where avoidable, the drills start a new page; a drill of
// several sheets may split between them, never inside one; colours of the plot and the bars are printed as they are.
constexpr std::string_view kStyle = R"(
@page { size: A4; margin: 15mm; }
* { box-sizing: border-box; }
body { font-family: "Noto Sans CJK SC", "Source Han Sans SC", "PingFang SC", "Microsoft YaHei", sans-serif; color: #111;
       margin: 0 auto; max-width: 180mm; padding: 8mm 0; font-size: 10.5pt; line-height: 1.4;
       -webkit-print-color-adjust: exact; print-color-adjust: exact; }
h1 { font-size: 18pt; margin: 0 0 4mm; }
h2 { font-size: 13pt; margin: 7mm 0 2mm; border-bottom: 0.4mm solid #1f4e79; break-after: avoid; }
h3 { font-size: 11pt; margin: 4mm 0 1.5mm; break-after: avoid; }
h4 { font-size: 10pt; margin: 0 0 1mm; }
.en { color: #555; font-weight: normal; }
.note { color: #444; font-size: 9.5pt; }
.print-hint { background: #eef3f8; padding: 2mm 3mm; border-radius: 1mm; }
dl { display: grid; grid-template-columns: max-content 1fr; gap: 1mm 5mm; margin: 0; }
dt { color: #444; }
dd { margin: 0; }
dd.pseudonym { font-weight: bold; font-size: 12pt; }
dd.notes { white-space: pre-wrap; }
table { border-collapse: collapse; width: 100%; margin: 1mm 0 2mm; break-inside: auto; }
tr { break-inside: avoid; }
th, td { border-bottom: 0.2mm solid #bbb; padding: 0.8mm 2mm; text-align: left; vertical-align: top; }
th { font-size: 9pt; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.units { display: grid; grid-template-columns: 1fr; gap: 2mm; }
.unit-table { break-inside: avoid; }
.trend svg { width: 100%; height: auto; break-inside: avoid; }
.bar { display: inline-block; width: 20mm; height: 2.5mm; background: #ddd; vertical-align: middle; }
.bar span { display: block; height: 100%; background: #1f4e79; }
section.drills { break-before: page; }
article.drill { break-inside: avoid; margin-bottom: 5mm; }
article.drill.sheets { break-inside: auto; }
ol.items { margin: 0 0 2mm; padding-left: 6mm; columns: 2; }
figure { margin: 0; break-inside: avoid; }
article.drill.sheets figure + figure { margin-top: 2mm; }
img.sheet { max-width: 100%; height: auto; border: 0.2mm solid #bbb; }
figcaption { font-size: 9pt; color: #444; }
@media print { .print-hint { display: none; } body { padding: 0; max-width: none; } }
)";

// The drill's distinct texts (by their pinyin, each with the Hanzi it was first typed in) in groups of kSheetTexts:
// as a clip's text (the Hanzi as typed, else the pinyin; parted by spaces), or as captions (readable, by middle dots).
std::vector<std::string> sheet_groups(const records::Drill& drill, bool captions) {
  std::vector<std::pair<std::string, std::string>> texts;  // (tone-numbered, as typed in Hanzi or "")
  const auto take = [&texts](const std::string& t, const std::string& hanzi) {
    if (t.empty() || std::any_of(texts.begin(), texts.end(), [&t](const auto& x) { return x.first == t; })) return;
    texts.emplace_back(t, hanzi);
  };
  for (const records::DrillItem& item : drill.items) {
    take(item.text, item.hanzi);
    take(item.pair_with, item.pair_hanzi);
  }
  std::vector<std::string> groups;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const auto& [numbered, hanzi] = texts[i];
    const std::string shown = captions ? text::readable_text(numbered, hanzi) : hanzi.empty() ? numbered : hanzi;
    if (i % kSheetTexts == 0)
      groups.push_back(shown);
    else
      groups.back() += (captions ? " · " : " ") + shown;
  }
  return groups;
}

}  // namespace

std::vector<std::string> drill_sheet_texts(const records::Drill& drill) { return sheet_groups(drill, false); }

std::vector<std::string> drill_sheet_captions(const records::Drill& drill) { return sheet_groups(drill, true); }

std::vector<records::SpokenAttempt> report_attempts(std::vector<records::SpokenAttempt> attempts) {
  std::sort(attempts.begin(), attempts.end(), [](const records::SpokenAttempt& a, const records::SpokenAttempt& b) {
    return std::pair{a.created_s, a.id} > std::pair{b.created_s, b.id};
  });
  if (attempts.size() > kReportAttemptRows) attempts.resize(kReportAttemptRows);
  return attempts;
}

std::vector<SheetChoice> report_sheet_choices(const std::vector<std::vector<std::string>>& sheet_texts) {
  std::vector<SheetChoice> chosen;
  for (std::size_t group = 0; chosen.size() < kMaxReportSheets; ++group) {
    bool more = false;
    for (std::size_t d = 0; d < sheet_texts.size() && chosen.size() < kMaxReportSheets; ++d) {
      if (group >= sheet_texts[d].size()) continue;
      more = true;
      chosen.push_back({d, group});
    }
    if (!more) break;
  }
  return chosen;
}

std::string weekly_trend_svg(const std::vector<records::Week>& weeks) {
  if (weeks.empty()) return "";
  // Plot area in SVG units (the image scales to the page width); the legend sits right of it.
  constexpr double kWidth = 680, kHeight = 250, kLeft = 46, kRight = 160, kTop = 10, kBottom = 44;
  constexpr double kPlotW = kWidth - kLeft - kRight, kPlotH = kHeight - kTop - kBottom;
  std::vector<double> day(weeks.size());
  for (std::size_t i = 0; i < weeks.size(); ++i) day[i] = static_cast<double>(iso_week_monday(weeks[i].week).value_or(0));
  const double first = day.front(), last = day.back();
  const auto x = [&](std::size_t i) { return last > first ? kLeft + (day[i] - first) / (last - first) * kPlotW : kLeft + kPlotW / 2; };
  const auto y = [&](double rate) { return kTop + (1.0 - std::clamp(rate, 0.0, 1.0)) * kPlotH; };

  std::string out = fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {} {}" role="img" aria-label="error rate per week, {} weeks" font-size="11" font-family="sans-serif">)",
      kWidth, kHeight, weeks.size());
  for (int g = 0; g <= 4; ++g) {
    const double gy = y(g / 4.0);
    out +=
        fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#ccc" stroke-width="0.6"/>)", kLeft, gy, kLeft + kPlotW, gy);
    out += fmt::format(R"(<text x="{}" y="{:.1f}" text-anchor="end" dominant-baseline="middle" fill="#444">{} %</text>)", kLeft - 5, gy,
                       g * 25);
  }
  out += fmt::format(R"(<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="#444" stroke-width="0.8"/>)", kLeft, kTop, kTop + kPlotH);
  out +=
      fmt::format(R"(<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="#444" stroke-width="0.8"/>)", kLeft, kTop + kPlotH, kLeft + kPlotW);
  // At most 8 week labels, the last always.
  const std::size_t step = (weeks.size() + 7) / 8;
  for (std::size_t i = 0; i < weeks.size(); ++i) {
    if (i % step != 0 && i + 1 != weeks.size()) continue;
    out += fmt::format(R"(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#444" stroke-width="0.8"/>)", x(i), kTop + kPlotH,
                       kTop + kPlotH + 4);
    out +=
        fmt::format(R"(<text x="{:.1f}" y="{}" text-anchor="middle" fill="#444">{}</text>)", x(i), kTop + kPlotH + 16, esc(weeks[i].week));
  }
  out += fmt::format(R"(<text x="{}" y="{}" text-anchor="middle" fill="#444">周 Week</text>)", kLeft + kPlotW / 2, kHeight - 6);

  double legend_y = kTop + 8;
  for (const Series& s : kSeries) {
    std::vector<double> rates(weeks.size());
    bool any = s.kind.empty();
    for (std::size_t i = 0; i < weeks.size(); ++i) {
      const records::Week& w = weeks[i];
      int n = w.errors;
      if (!s.kind.empty()) {
        const auto it = w.by_kind.find(std::string(s.kind));
        n = it == w.by_kind.end() ? 0 : it->second;
      }
      any = any || n > 0;
      rates[i] = w.attempts > 0 ? static_cast<double>(n) / w.attempts : 0.0;
    }
    if (!any) continue;  // a kind never seen adds only a flat line at 0
    const double width = s.kind.empty() ? 2.2 : 1.3;
    std::string points;
    for (std::size_t i = 0; i < weeks.size(); ++i) points += fmt::format("{}{:.1f},{:.1f}", i ? " " : "", x(i), y(rates[i]));
    out += fmt::format(R"(<polyline class="series" data-kind="{}" fill="none" stroke="{}" stroke-width="{}"{} points="{}"/>)",
                       s.kind.empty() ? "all" : s.kind, s.colour, width,
                       s.dash.empty() ? "" : fmt::format(R"( stroke-dasharray="{}")", s.dash), points);
    if (s.kind.empty())
      for (std::size_t i = 0; i < weeks.size(); ++i)
        out += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="3" fill="{}"><title>{}: {} / {}</title></circle>)", x(i), y(rates[i]),
                           s.colour, esc(weeks[i].week), weeks[i].errors, weeks[i].attempts);
    const double lx = kLeft + kPlotW + 12;
    out += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="{}" stroke-width="{}"{}/>)", lx, legend_y, lx + 22,
                       legend_y, s.colour, width, s.dash.empty() ? "" : fmt::format(R"( stroke-dasharray="{}")", s.dash));
    out += fmt::format(R"(<text x="{}" y="{:.1f}" dominant-baseline="middle">{} {}</text>)", lx + 27, legend_y, s.zh, s.en);
    legend_y += 17;
  }
  return out + "</svg>";
}

std::string progress_report_html(const ProgressReport& r) {
  const records::Child& c = r.data.child;
  std::string out = "<!doctype html>\n<html lang=\"zh-CN\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += fmt::format("<title>进步报告 Progress report · {}</title>\n", esc(c.pseudonym));
  out += "<link rel=\"icon\" href=\"data:,\">\n<style>" + std::string(kStyle) + std::string(kHeatmapStyle) + "</style>\n</head>\n<body>\n";
  out += fmt::format("<h1>{} · <span class=\"pseudonym\">{}</span></h1>\n", bi("进步报告", "Progress report"), esc(c.pseudonym));
  out += fmt::format(R"(<p class="print-hint">{}</p>)", bi("用浏览器的打印功能（Ctrl+P）打印本页或存为 PDF。",
                                                           "Print this page, or save it as PDF, with the browser's Print (Ctrl+P)."));
  out += "\n" + details_section(r.data, r.printed_date) + "\n" + analysis_section(r.analysis) + "\n" + trend_section(r.analysis) + "\n" +
         assignments_section(r.data) + "\n" + attempts_section(r.data) + "\n" + drills_section(r) + "\n</body>\n</html>\n";
  return out;
}

}  // namespace fayin::api
