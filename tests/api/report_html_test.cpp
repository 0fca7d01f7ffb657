// A drill's contact sheets in the printable report (api/report_html.cpp): drill_sheet_texts splits the drill's
// distinct texts (an item's, then its pair's) into consecutive groups of kSheetTexts; report_sheet_choices draws
// every drill's first sheet before any drill's second, at most kMaxReportSheets; the page shows every group, each
// captioned with its texts, or names the texts without a picture and why; a drill of at most kSheetTexts texts
// reads as it did when a drill had one sheet.
#include "api/report_html.hpp"

#include "api/report_heatmap.hpp"
#include "text/front_end.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace fayin::api {
namespace {

records::Drill drill_of(std::int64_t id, std::vector<records::DrillItem> items) {
  records::Drill d;
  d.id = id;
  d.name = "drill " + std::to_string(id);
  d.source = "hand";
  d.items = std::move(items);
  return d;
}

// Every occurrence of needle in haystack.
std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + needle.size())) ++n;
  return n;
}

// The pinyin of every <figcaption> of the page, in order, split at its spaces.
std::vector<std::vector<std::string>> caption_texts(const std::string& html) {
  static const std::string kOpen = R"(<figcaption>)", kPinyin = R"(<span lang="zh-Latn-pinyin">)";
  std::vector<std::vector<std::string>> out;
  for (auto at = html.find(kOpen); at != std::string::npos; at = html.find(kOpen, at + 1)) {
    const auto start = html.find(kPinyin, at) + kPinyin.size();
    std::istringstream words(html.substr(start, html.find("</span>", start) - start));
    out.emplace_back();
    for (std::string w; words >> w;)
      if (w != "·") out.back().push_back(w);
  }
  return out;
}

// A drill of ten distinct texts among pairs and repeats: ba1 pa1 ma1 fa1 | da1 ta1 na1 la1 | ga1 ka1.
const std::vector<records::DrillItem> kTenTexts = {{"ba1", "pa1", 2}, {"ma1", "", 1},    {"ba1", "", 1}, {"fa1", "da1", 1}, {"ta1", "", 1},
                                                   {"na1", "la1", 1}, {"pa1", "ma1", 1}, {"ga1", "", 1}, {"ka1", "ba1", 1}};
// As the report writes them: tone-marked.
const std::vector<std::string> kTen = {"bā", "pā", "mā", "fā", "dā", "tā", "nā", "lā", "gā", "kā"};

ProgressReport report_of(std::vector<records::Drill> drills) {
  ProgressReport r;
  r.data.child.pseudonym = "x";
  r.data.drills = std::move(drills);
  r.printed_date = "2026-01-01";
  return r;
}

TEST(DrillSheetTexts, GroupsTheDistinctTextsInOrderByFour) {
  const std::vector<std::string> groups = drill_sheet_texts(drill_of(1, kTenTexts));
  EXPECT_EQ(groups, (std::vector<std::string>{"ba1 pa1 ma1 fa1", "da1 ta1 na1 la1", "ga1 ka1"}));
  ASSERT_EQ(groups.size(), (kTen.size() + kSheetTexts - 1) / kSheetTexts);
}

TEST(DrillSheetTexts, RepeatsPairsAndEmptyDrills) {
  EXPECT_TRUE(drill_sheet_texts(drill_of(1, {})).empty());
  // A text repeated, alone or as a pair's second, counts once, where it first appears.
  EXPECT_EQ(drill_sheet_texts(drill_of(1, {{"zhi1", "zi1", 1}, {"zi1", "zhi1", 1}, {"zhi1", "", 3}})),
            std::vector<std::string>{"zhi1 zi1"});
  // Exactly kSheetTexts: one group; one more: a second group of one.
  EXPECT_EQ(drill_sheet_texts(drill_of(1, {{"a1", "b1", 1}, {"c1", "d1", 1}})), std::vector<std::string>{"a1 b1 c1 d1"});
  EXPECT_EQ(drill_sheet_texts(drill_of(1, {{"a1", "b1", 1}, {"c1", "d1", 1}, {"e1", "a1", 1}})),
            (std::vector<std::string>{"a1 b1 c1 d1", "e1"}));
  // A hundred items of one text each, all distinct: 25 groups, every text in one.
  std::vector<records::DrillItem> hundred;
  for (int i = 0; i < 100; ++i) hundred.push_back({"t" + std::to_string(i), "", 1});
  const std::vector<std::string> groups = drill_sheet_texts(drill_of(1, hundred));
  ASSERT_EQ(groups.size(), 25u);
  EXPECT_EQ(groups[24], "t96 t97 t98 t99");
}

// Texts typed in Hanzi go to the clip as typed, so that its sheet's labels read "知 zhī", and are captioned "知道 zhī
// dào"; a text is one text by its pinyin, with the Hanzi it was first typed in.
TEST(DrillSheetTexts, TextsTypedInHanziAreGivenAsTypedAndCaptionedAsRead) {
  const records::Drill d = drill_of(1, {{"zhi1 dao4", "zi1 dao4", 2, "知道", "资道"},
                                        {"zhi1", "", 1},
                                        {"zi1 dao4", "zhi1 dao4", 1},
                                        {"ni3 hao3 ma5", "", 1, "你好 ma5"},
                                        {"shi4", "", 1, "是"}});
  EXPECT_EQ(drill_sheet_texts(d), (std::vector<std::string>{"知道 资道 zhi1 你好 ma5", "是"}));
  EXPECT_EQ(drill_sheet_captions(d), (std::vector<std::string>{"知道 zhī dào · 资道 zī dào · zhī · 你好 nǐ hǎo ma", "是 shì"}));
  EXPECT_EQ(drill_sheet_captions(drill_of(2, kTenTexts)).back(), "gā · kā");
  ProgressReport r = report_of({d});
  r.sheets[{1, 0}] = {"png", ""};
  const std::string html = progress_report_html(r);
  EXPECT_NE(
      html.find(
          R"(alt="知道 zhī dào · 资道 zī dào · zhī · 你好 nǐ hǎo ma"><figcaption>1 / 2 · <span lang="zh">知道 zhī dào · 资道 zī dào)"),
      std::string::npos)
      << html;
  EXPECT_NE(html.find(R"(No picture</span> 2 / 2 · <span lang="zh">是 shì</span> (not drawn)</p>)"), std::string::npos);
}

// Each sheet's text, read by the text front end as a clip's text is, says what the drill's texts say, syllable by
// syllable: the characters are read as they were when the items were saved, also beside each other.
TEST(DrillSheetTexts, ASheetsTextReadsAsTheDrillsTexts) {
  const auto dictionary = text::default_hanzi_dictionary();
  if (!dictionary) GTEST_SKIP() << "no Hanzi dictionary: " << dictionary.error();
  const records::Drill d = drill_of(1, {{"zhi1 dao4", "zi1 dao4", 2, "知道", "资道"},
                                        {"yin2 hang2", "", 1, "银行"},
                                        {"bu2 shi4", "bu4 si4", 1, "不是", ""},
                                        {"ni3 hao3 ma5", "", 1, "你好 ma5"},
                                        {"yi1", "", 1, "一"},
                                        {"lao3 shi1", "lao3 si1", 1}});
  const std::vector<std::string> numbered = {"zhi1 dao4 zi1 dao4 yin2 hang2 bu2 shi4", "bu4 si4 ni3 hao3 ma5 yi1 lao3 shi1", "lao3 si1"};
  const std::vector<std::string> groups = drill_sheet_texts(d);
  ASSERT_EQ(groups.size(), numbered.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto syllables = text::parse_text(groups[g], *dictionary);
    ASSERT_TRUE(syllables.has_value()) << groups[g];
    EXPECT_EQ(text::to_tone_numbered(*syllables), numbered[g]) << groups[g];
  }
}

TEST(ReportSheetChoices, EveryDrillsFirstBeforeAnyDrillsSecondAtMostTheLimit) {
  EXPECT_TRUE(report_sheet_choices({}).empty());
  EXPECT_EQ(report_sheet_choices({{"a"}, {}, {"b", "c", "d"}}), (std::vector<SheetChoice>{{0, 0}, {2, 0}, {2, 1}, {2, 2}}));
  // Three drills of five sheets: the first three are drills' first, and no more than kMaxReportSheets in all.
  const std::vector<std::string> five(5, "x");
  const std::vector<SheetChoice> chosen = report_sheet_choices({five, five, five});
  ASSERT_EQ(chosen.size(), kMaxReportSheets);
  for (std::size_t i = 0; i < chosen.size(); ++i) EXPECT_EQ(chosen[i], (SheetChoice{i % 3, i / 3})) << i;
  // Ten drills of one sheet: the first kMaxReportSheets, as when a report drew one sheet per drill.
  const std::vector<SheetChoice> ten = report_sheet_choices(std::vector<std::vector<std::string>>(10, {"x"}));
  ASSERT_EQ(ten.size(), kMaxReportSheets);
  EXPECT_EQ(ten.back(), (SheetChoice{kMaxReportSheets - 1, 0}));
}

TEST(ReportHtml, ADrillOfTenTextsHasThreeCaptionedSheetsCoveringEveryText) {
  ProgressReport r = report_of({drill_of(7, kTenTexts)});
  for (std::size_t g = 0; g < 3; ++g) r.sheets[{7, g}] = {"png" + std::to_string(g), ""};
  const std::string html = progress_report_html(r);
  EXPECT_EQ(count(html, "<img class=\"sheet\""), 3u);
  const std::vector<std::vector<std::string>> caps = caption_texts(html);
  ASSERT_EQ(caps.size(), 3u);
  std::vector<std::string> shown;
  for (const std::vector<std::string>& c : caps) shown.insert(shown.end(), c.begin(), c.end());
  EXPECT_EQ(shown, kTen) << "every text in one caption, in the drill's order";
  EXPECT_NE(html.find("<figcaption>1 / 3 · <span"), std::string::npos);
  EXPECT_NE(html.find(R"(<figcaption>3 / 3 · <span lang="zh-Latn-pinyin">gā · kā</span></figcaption>)"), std::string::npos);
  EXPECT_NE(html.find(R"(<article class="drill sheets">)"), std::string::npos);
  // Several sheets may split across pages, but never inside one.
  EXPECT_NE(html.find("article.drill.sheets { break-inside: auto; }"), std::string::npos);
  EXPECT_NE(html.find("figure { margin: 0; break-inside: avoid; }"), std::string::npos);
  EXPECT_EQ(html.find("picture-missing"), std::string::npos);
}

TEST(ReportHtml, ASheetWithoutPictureNamesItsTextsAndWhy) {
  ProgressReport r = report_of({drill_of(7, kTenTexts)});
  r.sheets[{7, 0}] = {"png", ""};
  r.sheets[{7, 1}] = {"", "render queue full"};
  const std::string html = progress_report_html(r);
  EXPECT_EQ(count(html, "<img class=\"sheet\""), 1u);
  EXPECT_NE(html.find(R"(No picture</span> 2 / 3 · <span lang="zh-Latn-pinyin">dā · tā · nā · lā</span> (render queue full)</p>)"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find(R"(No picture</span> 3 / 3 · <span lang="zh-Latn-pinyin">gā · kā</span> (not drawn)</p>)"), std::string::npos);
}

TEST(ReportHtml, ADrillOfFourTextsReadsAsOneSheetDid) {
  ProgressReport r = report_of({drill_of(3, {{"zhi1", "zi1", 3}, {"shi4", "", 1}}), drill_of(4, {{"ma1", "", 1}})});
  r.sheets[{3, 0}] = {"png", ""};
  r.sheets[{4, 0}] = {"", "only the first 8 drills of a report get a picture"};
  const std::string html = progress_report_html(r);
  EXPECT_NE(html.find(R"(<article class="drill"><h3>drill 3</h3>)"), std::string::npos);
  EXPECT_NE(html.find(R"(alt="zhī · zī · shì"><figcaption><span lang="zh-Latn-pinyin">zhī · zī · shì</span></figcaption></figure>)"),
            std::string::npos);
  EXPECT_NE(html.find(R"(No picture</span> (only the first 8 drills of a report get a picture)</p>)"), std::string::npos);
  EXPECT_EQ(html.find(" / 1 · "), std::string::npos);
}

TEST(ReportHtml, TextsReadWithToneMarksAndALibraryWordsHanziAndNoDeviceSignIn) {
  ProgressReport r = report_of({drill_of(5, {{"lao3 shi1", "", 1}, {"zhi1", "zi1", 1}})});
  r.data.child.login_name = "tablet-7";
  const std::string html = progress_report_html(r);
  EXPECT_NE(html.find(R"(<li><span lang="zh-Latn-pinyin">老师 lǎo shī</span>)"), std::string::npos) << html;
  EXPECT_NE(html.find(R"(<span lang="zh-Latn-pinyin">zhī</span> / <span lang="zh-Latn-pinyin">zī</span>)"), std::string::npos);
  EXPECT_EQ(html.find("zhi1"), std::string::npos);
  EXPECT_EQ(html.find("tablet-7"), std::string::npos) << "the report is printed: no sign-in name on paper";
}

// Texts typed in Hanzi read as typed, then tone-marked: a drill's items, and the analysis's rows of a text the child's
// records typed one way only (records::analyse); a text typed two ways (shi4 as 是 and 事) reads in pinyin.
TEST(ReportHtml, TextsTypedInHanziReadAsTypedWhereTheyAreKnownOneWay) {
  records::DrillItem words{"zhi1 dao4", "zi1 dao4", 2};
  words.hanzi = "知道";
  ProgressReport r = report_of({drill_of(5, {words})});
  const auto record = [&](std::string target, std::string target_hanzi, std::string produced) {
    records::ErrorRecord e;
    e.id = static_cast<std::int64_t>(r.data.records.size()) + 1;
    e.target = std::move(target);
    e.target_hanzi = std::move(target_hanzi);
    e.produced = std::move(produced);
    r.data.records.push_back(e);
  };
  record("zhi1 dao4", "知道", "zi1 dao4");
  record("shi4", "是", "si4");
  record("shi4", "事", "si4");
  std::vector<records::Attempt> attempts;
  for (const records::ErrorRecord& e : r.data.records)
    attempts.push_back({e.target, e.produced, "2024-03-04", e.target_hanzi, e.produced_hanzi});
  r.analysis = records::analyse(attempts);
  const std::string html = progress_report_html(r);
  EXPECT_NE(html.find(R"(<li><span lang="zh-Latn-pinyin">知道 zhī dào</span> / <span lang="zh-Latn-pinyin">zī dào</span> × 2</li>)"),
            std::string::npos)
      << html;
  const std::string texts = html.substr(html.find(R"(class="texts")"));
  EXPECT_NE(texts.find(R"(<td><span lang="zh-Latn-pinyin">知道 zhī dào</span></td>)"), std::string::npos) << texts.substr(0, 1500);
  EXPECT_NE(texts.find(R"(<td><span lang="zh-Latn-pinyin">shì</span></td>)"), std::string::npos) << "typed two ways";
  EXPECT_EQ(html.find("是"), std::string::npos);
}

// The report's heatmaps (api/report_heatmap.cpp): the records page's matrices on paper, shaded by count on the page's
// doubling scale, the diagonal grey, each cell its count, and a legend up to the highest step used.
TEST(ReportHeatmap, StepsDoubleAsThePagesDo) {
  const std::vector<std::pair<int, int>> steps = {{1, 0}, {2, 1}, {3, 2}, {4, 2}, {5, 3}, {8, 3}, {9, 4}, {16, 4}, {17, 5}, {1000, 5}};
  for (const auto& [count, level] : steps) EXPECT_EQ(heat_level(count), level) << count;
}

TEST(ReportHtml, TheAnalysisHasTheHeatmapsOfInitialsFinalsAndTones) {
  ProgressReport r = report_of({});
  const std::vector<records::Attempt> attempts = {{"zhi1", "zi1", "2024-03-04"},
                                                  {"zhi1", "zi1", "2024-03-04"},
                                                  {"zhi1", "zhi1", "2024-03-05"},
                                                  {"shi4", "si4", "2024-03-05"},
                                                  {"ma1", "ma3", "2024-03-05"}};
  r.analysis = records::analyse(attempts);
  const std::string html = progress_report_html(r);
  EXPECT_EQ(count(html, R"(<figure class="heatmap">)"), 3u) << "initials, finals and tones";
  EXPECT_NE(html.find(R"(<td class="heat-l1" data-target="zh" data-produced="z" data-count="2">2</td>)"), std::string::npos) << html;
  EXPECT_NE(html.find(R"(<td class="heat-l0" data-target="sh" data-produced="s" data-count="1">1</td>)"), std::string::npos);
  EXPECT_NE(html.find(R"(<td class="heat-right" data-target="zh" data-produced="zh" data-count="1">1</td>)"), std::string::npos);
  EXPECT_NE(html.find(R"(data-target="zh" data-produced="s" data-count="0"></td>)"), std::string::npos) << "zero cells are blank";
  // The legend shows the steps up to the highest used (2: level 1), not beyond.
  EXPECT_NE(html.find(R"(<span class="heat-swatch heat-l1"></span> 2)"), std::string::npos);
  EXPECT_EQ(html.find(R"(<span class="heat-swatch heat-l2"></span>)"), std::string::npos);
  EXPECT_NE(html.find(".heat-l5 { background: #8f1d0a"), std::string::npos) << "the page's colours, in the report's style";
}

// The report's spoken attempts (record and compare): how many and how many became error records; the newest
// kReportAttemptRows listed newest first, each with what the teacher heard (the record made of it) or that nobody
// has yet; the rest counted, not listed. Paper plays nothing: no audio element, no link.
TEST(ReportHtml, ListsTheNewestSpokenAttemptsWithWhatWasHeard) {
  ProgressReport r = report_of({});
  EXPECT_NE(progress_report_html(r).find("The child has not recorded itself in a drill yet."), std::string::npos);
  records::ErrorRecord heard;
  heard.id = 90;
  heard.target = "zhi1";
  heard.produced = "zi1";
  r.data.records.push_back(heard);
  const std::int64_t day_s = 86400, first_s = 1'710'000'000;  // 2024-03-09 16:00 UTC
  for (int i = 0; i < 25; ++i) {
    records::SpokenAttempt a;
    a.id = 100 + i;
    a.text = i % 2 ? "shi4" : "zhi1";
    a.duration_ms = 1200 + i;
    a.created_s = first_s + i * day_s;
    a.record_id = i == 24 ? 90 : 0;  // the newest was made into the record zhi1 heard as zi1
    r.data.attempts.push_back(a);
  }
  std::swap(r.data.attempts[3], r.data.attempts[20]);  // the store's order is not the report's
  const std::string html = progress_report_html(r);
  const auto section = html.substr(html.find(R"(<section class="attempts">)"));
  const std::string attempts = section.substr(0, section.find("</section>"));
  EXPECT_NE(attempts.find(R"(<p class="attempt-count">25 <span lang="zh-CN">条录音</span>)"), std::string::npos) << attempts;
  EXPECT_NE(attempts.find(R"(1 <span lang="zh-CN">条已成为错误记录</span>)"), std::string::npos) << attempts;
  EXPECT_EQ(count(attempts, "<tr><td>"), kReportAttemptRows);
  const auto newest = attempts.find("<tr><td>2024-04-02</td>");
  ASSERT_NE(newest, std::string::npos) << "the newest, 24 days after the first: " << attempts;
  EXPECT_LT(newest, attempts.find("<tr><td>2024-04-01</td>")) << "newest first";
  EXPECT_EQ(attempts.find("<tr><td>2024-03-09</td>"), std::string::npos) << "the oldest five are counted, not listed";
  EXPECT_NE(
      attempts.find(
          R"(<td><span lang="zh-Latn-pinyin">zhī</span></td><td class="num">1.2 s</td><td><span lang="zh-Latn-pinyin">zī</span></td>)"),
      std::string::npos)
      << attempts;
  EXPECT_EQ(count(attempts, "not reviewed yet"), kReportAttemptRows - 1);
  EXPECT_NE(attempts.find("Only the newest 20 are listed."), std::string::npos);
  EXPECT_EQ(html.find("<audio"), std::string::npos);
  EXPECT_LT(html.find(R"(<section class="assignments">)"), html.find(R"(<section class="attempts">)"));
  EXPECT_LT(html.find(R"(<section class="attempts">)"), html.find(R"(<section class="drills">)"));
  const std::vector<records::SpokenAttempt> listed = report_attempts(r.data.attempts);
  ASSERT_EQ(listed.size(), kReportAttemptRows);
  EXPECT_EQ(listed.front().id, 124);
  EXPECT_EQ(listed.back().id, 105);
}

}  // namespace
}  // namespace fayin::api
