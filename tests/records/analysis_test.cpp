#include "records/analysis.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "text/library.hpp"

namespace fayin::records {
namespace {

using Kinds = std::vector<std::string>;

Kinds kinds_ok(std::string_view target, std::string_view produced) {
  auto kinds = error_kinds(target, produced);
  EXPECT_TRUE(kinds) << target << " -> " << produced << ": " << (kinds ? "" : kinds.error());
  return kinds ? *kinds : Kinds{"(error)"};
}

std::string kinds_error(std::string_view target, std::string_view produced) {
  auto kinds = error_kinds(target, produced);
  EXPECT_FALSE(kinds) << target << " -> " << produced << " gave " << (kinds ? kinds->size() : 0) << " kinds";
  return kinds ? std::string{} : kinds.error();
}

Attempt attempt(std::string target, std::string produced, std::string date = "2026-03-02") {
  return {std::move(target), std::move(produced), std::move(date)};
}

// Error kinds -----------------------------------------------------------------------------------------------

// The fallible texts and confusable pairs carry the Hanzi their records typed them in, where they typed them one way
// only; a text typed two ways, or in pinyin only, carries none.
TEST(AnalysisTexts, CarryTheHanziTypedOneWayOnly) {
  const std::vector<Attempt> attempts = {{"zhi1 dao4", "zi1 dao4", "2024-03-04", "知道", ""},
                                         {"zhi1 dao4", "zi1 dao4", "2024-03-05", "知道", "资道"},
                                         {"shi4", "si4", "2024-03-05", "是", ""},
                                         {"shi4", "si4", "2024-03-05", "事", ""},
                                         {"chi1", "ci1", "2024-03-05"}};
  const Analysis a = analyse(attempts);
  std::map<std::string, std::string> texts;
  for (const TextRate& t : a.fallible_texts) texts[t.text] = t.hanzi;
  EXPECT_EQ(texts, (std::map<std::string, std::string>{{"zhi1 dao4", "知道"}, {"shi4", ""}, {"chi1", ""}}));
  ASSERT_EQ(a.confusable_pairs.size(), 3u);
  for (const PairCount& p : a.confusable_pairs) {
    if (p.a != "zhi1 dao4") {
      EXPECT_EQ(p.a_hanzi + p.b_hanzi, "") << p.a << " / " << p.b;
      continue;
    }
    EXPECT_EQ(p.b, "zi1 dao4");
    EXPECT_EQ(p.a_hanzi, "知道");
    EXPECT_EQ(p.b_hanzi, "资道") << "heard as, typed once in Hanzi";
  }
}

TEST(AnalysisKinds, FlatForRetroflexIsRetroflex) {
  EXPECT_EQ(kinds_ok("zhi1", "zi1"), Kinds{"retroflex"});  // the apical vowel follows the initial: no final error
  EXPECT_EQ(kinds_ok("zi1", "zhi1"), Kinds{"retroflex"});
  EXPECT_EQ(kinds_ok("chi1", "ci1"), Kinds{"retroflex"});
  EXPECT_EQ(kinds_ok("shi4", "si4"), Kinds{"retroflex"});
  EXPECT_EQ(kinds_ok("zhang1", "zang1"), Kinds{"retroflex"});
}

TEST(AnalysisKinds, RForLZOrZeroInitialIsRetroflex) {
  EXPECT_EQ(kinds_ok("ri4", "li4"), Kinds{"retroflex"});
  EXPECT_EQ(kinds_ok("li4", "ri4"), Kinds{"retroflex"});
  EXPECT_EQ(kinds_ok("ri4", "zi4"), Kinds{"retroflex"});
  EXPECT_EQ(kinds_ok("ri4", "yi4"), Kinds{"retroflex"});               // y spells the zero initial
  EXPECT_EQ(kinds_ok("rou4", "you4"), (Kinds{"retroflex", "final"}));  // ou vs iou
}

TEST(AnalysisKinds, OtherInitialPairsAreInitial) {
  EXPECT_EQ(kinds_ok("ge1", "de1"), Kinds{"initial"});
  EXPECT_EQ(kinds_ok("xi1", "qi1"), Kinds{"initial"});
  EXPECT_EQ(kinds_ok("ri1", "chi1"), Kinds{"initial"});  // Table 2's ri/chi: both retroflex
  EXPECT_EQ(kinds_ok("zhi1", "ji1"), Kinds{"initial"});  // zh vs j is not a flat/retroflex pair
  EXPECT_EQ(kinds_ok("zhi1", "chi1"), Kinds{"initial"});
  EXPECT_EQ(kinds_ok("zi1", "ci1"), Kinds{"initial"});
}

TEST(AnalysisKinds, FinalsAndTones) {
  EXPECT_EQ(kinds_ok("a1", "o1"), Kinds{"final"});
  EXPECT_EQ(kinds_ok("zi1", "zu1"), Kinds{"final"});
  EXPECT_EQ(kinds_ok("ma1", "ma3"), Kinds{"tone"});
  EXPECT_EQ(kinds_ok("ma1", "ma"), Kinds{"tone"});  // toneless is neutral, tone 5
  EXPECT_EQ(kinds_ok("zhi1", "zi3"), (Kinds{"retroflex", "tone"}));
  EXPECT_EQ(kinds_ok("ge1", "duo3"), (Kinds{"initial", "final", "tone"}));
}

TEST(AnalysisKinds, EachKindOnceInFixedOrderOverSyllables) {
  EXPECT_EQ(kinds_ok("zhi1 shi4", "zi1 si4"), Kinds{"retroflex"});
  // The tone error comes first in the text, the retroflex one last: the order is still the documented one.
  EXPECT_EQ(kinds_ok("ma1 ge1 zhi1", "ma3 de1 zi1"), (Kinds{"retroflex", "initial", "tone"}));
}

TEST(AnalysisKinds, CorrectAttemptHasNoKinds) {
  EXPECT_EQ(kinds_ok("zhi1", "zhi1"), Kinds{});
  EXPECT_EQ(kinds_ok("zhi1 shi4", "zhī shì"), Kinds{});  // tone marks and numbers spell the same text
}

TEST(AnalysisKinds, SyllableCountMismatchIsAnError) {
  const std::string e = kinds_error("zhi1 shi4", "zi1");
  EXPECT_NE(e.find("produced"), std::string::npos) << e;
  EXPECT_NE(e.find('1'), std::string::npos) << e;
  EXPECT_NE(e.find('2'), std::string::npos) << e;
}

TEST(AnalysisKinds, UnparseableTextErrorNamesWhich) {
  const std::string target = kinds_error("zhx1", "zi1");
  EXPECT_TRUE(target.starts_with("target: ")) << target;
  EXPECT_NE(target.find("zhx1"), std::string::npos) << target;
  const std::string produced = kinds_error("zhi1", "zhi1 gi1");
  EXPECT_TRUE(produced.starts_with("produced: ")) << produced;
  EXPECT_NE(produced.find("gi1"), std::string::npos) << produced;
  EXPECT_TRUE(kinds_error("知", "zhi1").starts_with("target: "));  // no Hanzi dictionary here
  EXPECT_TRUE(kinds_error("", "zhi1").starts_with("target: "));
  EXPECT_TRUE(kinds_error("zhi1", " , ").starts_with("produced: "));
}

// Confusion matrices ----------------------------------------------------------------------------------------

TEST(AnalysisConfusion, HandMadeSetGivesExactLabelsAndCounts) {
  const std::vector<Attempt> attempts = {
      attempt("zhi1", "zi1"),      attempt("zhi1", "zhi1"), attempt("zi1", "zi1"),
      attempt("a1", "o1"),         attempt("ma1", "ma3"),   attempt("zhx1", "zi1"),  // does not parse: skipped
      attempt("zhi1 shi4", "zi1"),                                                   // syllable counts differ: skipped
  };
  const Analysis a = analyse(attempts);
  EXPECT_EQ(a.attempts, 5);
  EXPECT_EQ(a.errors, 3);

  // Zero initial first, then text::initials() order (b p m f ... zh ch sh r z c s); only those that occur.
  EXPECT_EQ(a.initials.labels, (std::vector<std::string>{"∅", "m", "zh", "z"}));
  EXPECT_EQ(a.initials.counts, (std::vector<std::vector<int>>{
                                   {1, 0, 0, 0},
                                   {0, 1, 0, 0},
                                   {0, 0, 1, 1},
                                   {0, 0, 0, 1},
                               }));
  // zhi heard as zi counts on the -i[ʅ] diagonal: its vowel is the initial's, as error_kinds has it.
  EXPECT_EQ(a.finals.labels, (std::vector<std::string>{"a", "o", "-i[ɿ]", "-i[ʅ]"}));
  EXPECT_EQ(a.finals.counts, (std::vector<std::vector<int>>{
                                 {1, 1, 0, 0},
                                 {0, 0, 0, 0},
                                 {0, 0, 1, 0},
                                 {0, 0, 0, 2},
                             }));
  EXPECT_EQ(a.tones.labels, (std::vector<std::string>{"1", "3"}));
  EXPECT_EQ(a.tones.counts, (std::vector<std::vector<int>>{{4, 1}, {0, 0}}));
}

TEST(AnalysisConfusion, CountsEverySyllableAndSumsToThem) {
  const std::vector<Attempt> attempts = {attempt("zhi1 shi4", "zi1 si4"), attempt("zhi1 shi4", "zhi1 shi4"),
                                         attempt("ni3 hao3", "ni3 hao3")};
  const Analysis a = analyse(attempts);
  for (const Confusion* c : {&a.initials, &a.finals, &a.tones}) {
    ASSERT_EQ(c->counts.size(), c->labels.size());
    int total = 0;
    for (const auto& row : c->counts) {
      ASSERT_EQ(row.size(), c->labels.size());
      for (int n : row) total += n;
    }
    EXPECT_EQ(total, 6);  // syllables, in every matrix
  }
  EXPECT_EQ(a.initials.labels, (std::vector<std::string>{"n", "h", "zh", "sh", "z", "s"}));
  EXPECT_EQ(a.tones.labels, (std::vector<std::string>{"1", "3", "4"}));
}

TEST(AnalysisConfusion, EmptyInputGivesEmptyAnalysis) {
  const Analysis a = analyse({});
  EXPECT_EQ(a.attempts, 0);
  EXPECT_TRUE(a.initials.labels.empty());
  EXPECT_TRUE(a.initials.counts.empty());
  EXPECT_TRUE(a.fallible_texts.empty());
  EXPECT_TRUE(a.confusable_pairs.empty());
  EXPECT_TRUE(a.weeks.empty());
  EXPECT_TRUE(a.units.empty());
}

// Fallible texts and confusable pairs -----------------------------------------------------------------------

TEST(AnalysisFallible, RankedByRateThenErrorsThenText) {
  std::vector<Attempt> attempts = {
      attempt("a1", "o1"),   attempt("a1", "e1"),                                                  // 2/2
      attempt("o1", "a1"),                                                                         // 1/1
      attempt("e1", "i1"),                                                                         // 1/1
      attempt("ma1", "ma3"), attempt("ma1", "ma2"), attempt("ma1", "ma1"), attempt("ma1", "ma1"),  // 2/4
      attempt("ge1", "de1"), attempt("gē", "gē"),                                                  // 1/2
      attempt("de1", "de1"), attempt("de1", "de1"),                                                // 0/2
  };
  const Analysis a = analyse(attempts);
  ASSERT_EQ(a.fallible_texts.size(), 5u);
  const std::vector<std::string> order = {"a1", "e1", "o1", "ma1", "ge1"};
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(a.fallible_texts[i].text, order[i]) << i;
  EXPECT_EQ(a.fallible_texts[0].attempts, 2);
  EXPECT_EQ(a.fallible_texts[0].errors, 2);
  EXPECT_DOUBLE_EQ(a.fallible_texts[0].rate, 1.0);
  EXPECT_EQ(a.fallible_texts[3].attempts, 4);
  EXPECT_EQ(a.fallible_texts[3].errors, 2);
  EXPECT_DOUBLE_EQ(a.fallible_texts[3].rate, 0.5);
  EXPECT_EQ(a.fallible_texts[4].attempts, 2);  // "gē" is ge1
  EXPECT_DOUBLE_EQ(a.fallible_texts[4].rate, 0.5);
}

TEST(AnalysisPairs, CountBothDirectionsOrderedByCountThenAThenB) {
  std::vector<Attempt> attempts;
  for (int i = 0; i < 3; ++i) attempts.push_back(attempt("zhi1", "zi1"));
  for (int i = 0; i < 2; ++i) attempts.push_back(attempt("zi1", "zhi1"));
  for (int i = 0; i < 5; ++i) attempts.push_back(attempt("si1", "shi1"));
  attempts.push_back(attempt("a1", "o1"));
  attempts.push_back(attempt("a1", "e1"));
  attempts.push_back(attempt("zhi1", "zhi1"));  // correct: no pair
  const Analysis a = analyse(attempts);
  ASSERT_EQ(a.confusable_pairs.size(), 4u);
  const PairCount& shi = a.confusable_pairs[0];  // count 5, and "shi1" < "zhi1"
  EXPECT_EQ(shi.a, "shi1");
  EXPECT_EQ(shi.b, "si1");
  EXPECT_EQ(shi.a_heard_as_b, 0);
  EXPECT_EQ(shi.b_heard_as_a, 5);
  EXPECT_EQ(shi.count, 5);
  const PairCount& zhi = a.confusable_pairs[1];
  EXPECT_EQ(zhi.a, "zhi1");  // byte order: 'h' < 'i'
  EXPECT_EQ(zhi.b, "zi1");
  EXPECT_EQ(zhi.a_heard_as_b, 3);
  EXPECT_EQ(zhi.b_heard_as_a, 2);
  EXPECT_EQ(zhi.count, 5);
  EXPECT_EQ(a.confusable_pairs[2].a, "a1");
  EXPECT_EQ(a.confusable_pairs[2].b, "e1");
  EXPECT_EQ(a.confusable_pairs[3].b, "o1");
  EXPECT_EQ(a.confusable_pairs[3].count, 1);
}

// ISO weeks -------------------------------------------------------------------------------------------------

TEST(AnalysisIsoWeek, YearBoundaries) {
  EXPECT_EQ(iso_week("2026-12-31"), "2026-W53");
  EXPECT_EQ(iso_week("2027-01-01"), "2026-W53");
  EXPECT_EQ(iso_week("2027-01-03"), "2026-W53");
  EXPECT_EQ(iso_week("2027-01-04"), "2027-W01");
  EXPECT_EQ(iso_week("2024-12-30"), "2025-W01");
  EXPECT_EQ(iso_week("2026-01-01"), "2026-W01");
  EXPECT_EQ(iso_week("2021-01-03"), "2020-W53");
  EXPECT_EQ(iso_week("2026-12-14"), "2026-W51");
  EXPECT_EQ(iso_week("2024-02-29"), "2024-W09");
  EXPECT_EQ(iso_week("2000-02-29"), "2000-W09");
}

TEST(AnalysisIsoWeek, RejectsMalformedAndImpossibleDates) {
  for (std::string_view bad :
       {"", "2026-02-30", "2023-02-29", "2100-02-29", "2026-13-01", "2026-00-10", "2026-01-00", "2026-01-32", "2026-04-31", "2026-1-05",
        "2026/01/05", "20260105", "2026-01-05 ", " 2026-01-05", "2026-01-5x", "+026-01-05", "0000-01-01"}) {
    EXPECT_EQ(iso_week(bad), "") << bad;
  }
}

// Every day of 2000-2040 agrees with the C library's %G-W%V, and weeks change on Mondays only.
TEST(AnalysisIsoWeek, AgreesWithStrftimeOverFortyYears) {
  using namespace std::chrono;
  std::string previous;
  for (sys_days d = sys_days{2000y / January / 1}; d < sys_days{2041y / January / 1}; d += days{1}) {
    const year_month_day ymd{d};
    std::tm tm{};
    tm.tm_year = static_cast<int>(ymd.year()) - 1900;
    tm.tm_mon = static_cast<int>(static_cast<unsigned>(ymd.month())) - 1;
    tm.tm_mday = static_cast<int>(static_cast<unsigned>(ymd.day()));
    tm.tm_wday = static_cast<int>(weekday{d}.c_encoding());
    tm.tm_yday = static_cast<int>((d - sys_days{ymd.year() / January / 1}).count());
    char date[16], expected[16];
    std::strftime(date, sizeof date, "%Y-%m-%d", &tm);
    std::strftime(expected, sizeof expected, "%G-W%V", &tm);
    const std::string week = iso_week(date);
    ASSERT_EQ(week, expected) << date;
    if (!previous.empty()) { ASSERT_EQ(week != previous, weekday{d} == Monday) << date; }
    previous = week;
  }
}

// Weeks and units -------------------------------------------------------------------------------------------

TEST(AnalysisWeeks, AscendingWithAttemptsErrorsAndKinds) {
  const std::vector<Attempt> attempts = {
      attempt("zhi1", "zi3", "2027-01-04"),                                       // 2027-W01
      attempt("zhi1", "zi1", "2026-12-31"), attempt("ma1", "ma3", "2027-01-02"),  // 2026-W53
      attempt("ge1", "ge1", "2026-12-28"),  attempt("ge1", "de1", "2026-12-29"),
      attempt("a1", "o1", "not a date"),  // counted, but in no week
  };
  const Analysis a = analyse(attempts);
  EXPECT_EQ(a.attempts, 6);
  EXPECT_EQ(a.errors, 5);
  ASSERT_EQ(a.weeks.size(), 2u);
  const Week& w53 = a.weeks[0];
  EXPECT_EQ(w53.week, "2026-W53");
  EXPECT_EQ(w53.attempts, 4);
  EXPECT_EQ(w53.errors, 3);
  EXPECT_EQ(w53.by_kind, (std::map<std::string, int>{{"initial", 1}, {"retroflex", 1}, {"tone", 1}}));
  const Week& w01 = a.weeks[1];
  EXPECT_EQ(w01.week, "2027-W01");
  EXPECT_EQ(w01.attempts, 1);
  EXPECT_EQ(w01.errors, 1);
  EXPECT_EQ(w01.by_kind, (std::map<std::string, int>{{"retroflex", 1}, {"tone", 1}}));
}

TEST(AnalysisUnits, TargetUnitsWithErrorsByErrorsThenName) {
  const std::vector<Attempt> attempts = {
      attempt("zhi1", "zi1", "2026-03-02"), attempt("zhi1", "zhi1", "2026-03-03"),  // 2026-W10
      attempt("zhi1", "zi1", "2026-03-09"), attempt("ma1", "ma3", "2026-03-10"),    // 2026-W11
      attempt("zi1", "zi1", "2026-03-10"),  attempt("a1", "o1", "2026-03-11"),
  };
  const Analysis a = analyse(attempts);
  // zi1 heard for zhi1 is zh's error, not -i[ʅ]'s; "z" was only heard, never a target with an error.
  ASSERT_EQ(a.units.size(), 3u);
  const UnitTrend& zh = a.units[0];
  EXPECT_EQ(zh.unit, "zh");
  ASSERT_EQ(zh.weeks.size(), 2u);
  EXPECT_EQ(zh.weeks[0].week, "2026-W10");
  EXPECT_EQ(zh.weeks[0].attempts, 2);
  EXPECT_EQ(zh.weeks[0].errors, 1);
  EXPECT_EQ(zh.weeks[1].week, "2026-W11");
  EXPECT_EQ(zh.weeks[1].attempts, 1);
  EXPECT_EQ(zh.weeks[1].errors, 1);
  EXPECT_EQ(a.units[1].unit, "a");  // one error each: by name, "a" < "tone 1"
  ASSERT_EQ(a.units[1].weeks.size(), 1u);
  EXPECT_EQ(a.units[1].weeks[0].week, "2026-W11");
  EXPECT_EQ(a.units[1].weeks[0].attempts, 2);  // ma1 and a1
  EXPECT_EQ(a.units[1].weeks[0].errors, 1);
  const UnitTrend& tone = a.units[2];
  EXPECT_EQ(tone.unit, "tone 1");
  ASSERT_EQ(tone.weeks.size(), 2u);
  EXPECT_EQ(tone.weeks[0].attempts, 2);
  EXPECT_EQ(tone.weeks[0].errors, 0);
  EXPECT_EQ(tone.weeks[1].attempts, 4);
  EXPECT_EQ(tone.weeks[1].errors, 1);
}

TEST(AnalysisUnits, ZeroInitialIsNamedLikeItsLabel) {
  const Analysis a = analyse(std::vector<Attempt>{attempt("yi4", "ri4")});
  ASSERT_EQ(a.units.size(), 1u);
  EXPECT_EQ(a.units[0].unit, "∅");
}

// The paper's §2 -------------------------------------------------------------------------------------------

// 20 children, as the paper recorded, each saying both texts of each of Table 2's pairs ten times. Most
// mistake flat for retroflex initials and back (0-5 times per text, by child); every other pair is confused
// 0-2 times, and some children also miss tones. The analysis must find §2's result: zi/zhi, ci/chi and
// si/shi are the pairs most often confused.
TEST(AnalysisPaper, FlatRetroflexPairsOfTwentyChildrenRankFirst) {
  constexpr int kChildren = 20;
  constexpr int kAttemptsPerText = 10;
  const std::set<std::string_view> flat_retroflex = {"zi-zhi", "ci-chi", "si-shi"};
  std::vector<Attempt> attempts;
  for (int child = 0; child < kChildren; ++child) {
    int pair_index = 0;
    for (const text::ConfusablePair& pair : text::confusable_pairs()) {
      const int errors = flat_retroflex.contains(pair.id) ? child % 6 : (child * 5 + pair_index) % 3;
      for (const auto& [said, heard] : {std::pair{pair.a, pair.b}, std::pair{pair.b, pair.a}}) {
        for (int i = 0; i < kAttemptsPerText; ++i) {
          attempts.push_back(attempt(std::string(said), std::string(i < errors ? heard : said), "2026-03-02"));
        }
      }
      ++pair_index;
    }
    if (child % 4 == 0) attempts.push_back(attempt("ma1", "ma3"));
  }
  const Analysis a = analyse(attempts);
  EXPECT_EQ(a.attempts, kChildren * 10 * 2 * kAttemptsPerText + kChildren / 4);

  ASSERT_GE(a.confusable_pairs.size(), 10u);
  std::set<std::pair<std::string, std::string>> top;
  for (int i = 0; i < 3; ++i) top.insert({a.confusable_pairs[i].a, a.confusable_pairs[i].b});
  EXPECT_EQ(top, (std::set<std::pair<std::string, std::string>>{{"chi1", "ci1"}, {"shi1", "si1"}, {"zhi1", "zi1"}}));
  for (int i = 0; i < 3; ++i) {
    const PairCount& p = a.confusable_pairs[i];
    EXPECT_EQ(p.a_heard_as_b, p.b_heard_as_a) << p.a;                      // the children erred both ways alike
    EXPECT_EQ(p.count, 2 * (3 * (0 + 1 + 2 + 3 + 4 + 5) + 0 + 1)) << p.a;  // child % 6 over 20 children, twice
    EXPECT_GT(p.count, a.confusable_pairs[3].count) << p.a;
  }
  EXPECT_EQ(a.weeks.at(0).by_kind.at("retroflex"), a.confusable_pairs[0].count * 3);

  // The initials' largest confusions are the same three pairs, both ways.
  const auto& labels = a.initials.labels;
  std::set<std::pair<std::string, std::string>> worst;
  int max_off_diagonal = 0;
  for (std::size_t r = 0; r < labels.size(); ++r) {
    for (std::size_t c = 0; c < labels.size(); ++c) {
      if (r != c) max_off_diagonal = std::max(max_off_diagonal, a.initials.counts[r][c]);
    }
  }
  for (std::size_t r = 0; r < labels.size(); ++r) {
    for (std::size_t c = 0; c < labels.size(); ++c) {
      if (r != c && a.initials.counts[r][c] == max_off_diagonal) worst.insert({labels[r], labels[c]});
    }
  }
  EXPECT_EQ(worst,
            (std::set<std::pair<std::string, std::string>>{{"zh", "z"}, {"z", "zh"}, {"ch", "c"}, {"c", "ch"}, {"sh", "s"}, {"s", "sh"}}));
}

}  // namespace
}  // namespace fayin::records
