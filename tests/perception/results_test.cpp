// A test's results and CSV exports (server/perception/results.hpp) against a small example worked by hand:
// the cells per item and condition, their Wilson intervals (Python's math, the formula written out) and rating
// summaries, empty cells without figures, and RFC 4180 quoting.
#include "perception/results.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace fayin::perception {
namespace {

// Two pairs under two conditions (front/cm, side/cm), two raters, one repetition: 4 trials each, 8 expected.
Test pair_test() {
  perception::Test t;
  t.id = 7;
  t.kind = TestKind::discrimination;
  t.views = {View::front, View::side};
  t.models = {Model::cm};
  // The first pair typed in Hanzi (知 / 资), the second in pinyin.
  t.items = {Item{11, 0, "zhi1", "zi1", "", "知", "资"}, Item{12, 1, "shi1", "si1", ""}};
  t.raters = {Rater{3, "rater.a", 1, 0}, Rater{4, "rater.b", 2, 0}};
  return t;
}

Answer pair_answer(std::int64_t id, std::int64_t rater, int trial, std::int64_t item, View view, std::string shown, std::string first,
                   int ms) {
  Answer a;
  a.id = id;
  a.test_id = 7;
  a.rater_id = rater;
  a.trial = trial;
  a.item_id = item;
  a.condition = {view, Model::cm};
  a.correct = shown == first;
  a.shown_first = std::move(shown);
  a.first = std::move(first);
  a.response_ms = ms;
  a.answered_s = 1000 + id;
  return a;
}

// zhi1/zi1 front: 2 of 2; zhi1/zi1 side: 1 of 2; shi1/si1 front: 0 of 1; shi1/si1 side: none.
std::vector<Answer> pair_answers() {
  return {pair_answer(1, 3, 0, 11, View::front, "zhi1", "zhi1", 1000), pair_answer(2, 3, 1, 11, View::side, "zi1", "zi1", 2000),
          pair_answer(3, 3, 2, 12, View::front, "si1", "shi1", 600), pair_answer(4, 4, 0, 11, View::front, "zi1", "zi1", 400),
          pair_answer(5, 4, 3, 11, View::side, "zhi1", "zi1", 1500)};
}

void expect_cell(const Cell& c, int trials, int correct, double low, double high, double mean_ms, const char* what) {
  EXPECT_FALSE(c.empty()) << what;
  EXPECT_EQ(c.answers, trials) << what;
  EXPECT_EQ(c.rate.successes, correct) << what;
  EXPECT_DOUBLE_EQ(c.rate.rate, static_cast<double>(correct) / trials) << what;
  EXPECT_NEAR(c.rate.low, low, 5e-5) << what;
  EXPECT_NEAR(c.rate.high, high, 5e-5) << what;
  EXPECT_DOUBLE_EQ(c.mean_response_ms, mean_ms) << what;
}

TEST(Results, DiscriminationCellsMatchTheHandComputation) {
  const Results r = results(pair_test(), pair_answers());
  EXPECT_EQ(r.answered, 5);
  EXPECT_EQ(r.expected, 8);
  EXPECT_FALSE(r.empty());
  ASSERT_EQ(r.items.size(), 2u);
  ASSERT_EQ(r.items[0].by_condition.size(), 2u);
  expect_cell(r.items[0].by_condition[0], 2, 2, 0.3424, 1.0, 700.0, "zhi1/zi1 front");
  expect_cell(r.items[0].by_condition[1], 2, 1, 0.0945, 0.9055, 1750.0, "zhi1/zi1 side");
  expect_cell(r.items[0].overall, 4, 3, 0.3006, 0.9544, 1225.0, "zhi1/zi1");
  expect_cell(r.items[1].by_condition[0], 1, 0, 0.0, 0.7935, 600.0, "shi1/si1 front");
  EXPECT_TRUE(r.items[1].by_condition[1].empty()) << "no answers: no figures, not 0 %";
  EXPECT_TRUE(r.items[1].by_condition[1].rate.empty);
  expect_cell(r.items[1].overall, 1, 0, 0.0, 0.7935, 600.0, "shi1/si1");
  expect_cell(r.by_condition[0], 3, 2, 0.2077, 0.9385, 2000.0 / 3, "front");
  expect_cell(r.by_condition[1], 2, 1, 0.0945, 0.9055, 1750.0, "side");
  expect_cell(r.overall, 5, 3, 0.2307, 0.8824, 1100.0, "overall");
  // Per rater over the whole test: rater.a 2 of 3 (answers 1-3), rater.b 1 of 2 (answers 4-5).
  ASSERT_EQ(r.by_rater.size(), 2u);
  EXPECT_EQ(r.by_rater[0].rater, 3);
  EXPECT_EQ(r.by_rater[0].name, "rater.a");
  expect_cell(r.by_rater[0].overall, 3, 2, 0.2077, 0.9385, 3600.0 / 3, "rater.a");
  EXPECT_EQ(r.by_rater[1].rater, 4);
  expect_cell(r.by_rater[1].overall, 2, 1, 0.0945, 0.9055, 950.0, "rater.b");
}

TEST(Results, NoAnswersIsEmptyEverywhere) {
  const Results r = results(pair_test(), {});
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.expected, 8);
  EXPECT_TRUE(r.overall.empty());
  for (const ItemResults& i : r.items) {
    EXPECT_TRUE(i.overall.empty());
    for (const Cell& c : i.by_condition) EXPECT_TRUE(c.empty());
  }
  // An answer naming an item or condition the test lacks is not counted.
  std::vector<Answer> stray = {pair_answer(1, 3, 0, 99, View::front, "a", "a", 1), pair_answer(2, 3, 1, 11, View::both, "a", "a", 1)};
  EXPECT_TRUE(results(pair_test(), stray).empty());
  ASSERT_EQ(r.by_rater.size(), 2u);
  EXPECT_TRUE(r.by_rater[0].overall.empty()) << "a rater without answers has no figures";
}

TEST(Results, ResultsCsvIsTheHandComputationRowByRow) {
  const perception::Test t = pair_test();
  const std::string csv = results_csv(t, results(t, pair_answers()));
  EXPECT_EQ(csv,
            "item,a,b,view,model,trials,correct,rate,low,high,mean_response_ms,a_read,b_read,a_hanzi,b_hanzi\r\n"
            "1,zhi1,zi1,front,cm,2,2,1.0000,0.3424,1.0000,700.0,知 zhī,资 zī,知,资\r\n"
            "1,zhi1,zi1,side,cm,2,1,0.5000,0.0945,0.9055,1750.0,知 zhī,资 zī,知,资\r\n"
            "2,shi1,si1,front,cm,1,0,0.0000,0.0000,0.7935,600.0,shī,sī,,\r\n"
            "2,shi1,si1,side,cm,0,,,,,,shī,sī,,\r\n"
            "1,zhi1,zi1,all,,4,3,0.7500,0.3006,0.9544,1225.0,知 zhī,资 zī,知,资\r\n"
            "2,shi1,si1,all,,1,0,0.0000,0.0000,0.7935,600.0,shī,sī,,\r\n"
            "all,,,front,cm,3,2,0.6667,0.2077,0.9385,666.7,,,,\r\n"
            "all,,,side,cm,2,1,0.5000,0.0945,0.9055,1750.0,,,,\r\n"
            "all,,,all,all,5,3,0.6000,0.2307,0.8824,1100.0,,,,\r\n");
}

TEST(Results, AnswersCsvHasOneRowPerAnswer) {
  const perception::Test t = pair_test();
  const std::string csv = answers_csv(t, pair_answers());
  EXPECT_EQ(csv,
            "answer,rater,rater_name,trial,item,a,b,repetition,view,model,shown_first,first,correct,response_ms,answered_s,a_read,b_read,a_"
            "hanzi,b_hanzi\r\n"
            "1,3,rater.a,0,1,zhi1,zi1,1,front,cm,zhi1,zhi1,1,1000,1001,知 zhī,资 zī,知,资\r\n"
            "2,3,rater.a,1,1,zhi1,zi1,1,side,cm,zi1,zi1,1,2000,1002,知 zhī,资 zī,知,资\r\n"
            "3,3,rater.a,2,2,shi1,si1,1,front,cm,si1,shi1,0,600,1003,shī,sī,,\r\n"
            "4,4,rater.b,0,1,zhi1,zi1,1,front,cm,zi1,zi1,1,400,1004,知 zhī,资 zī,知,资\r\n"
            "5,4,rater.b,3,1,zhi1,zi1,1,side,cm,zhi1,zi1,0,1500,1005,知 zhī,资 zī,知,资\r\n");
}

// Three texts, one condition; scores 5, 4, 3 for the first (mean 4, sd 1), 2 for the second, none for the third.
TEST(Results, RatingCellsAreMeanSpreadAndHistogram) {
  perception::Test t;
  t.id = 8;
  t.kind = TestKind::rating;
  t.views = {View::both};
  t.models = {Model::fitted};
  // Typed in Hanzi, mixed (its _read column has the characters, then the whole reading once), in pinyin.
  t.items = {Item{21, 0, "zhi1 shi4", "", "lab_001", "知识"}, Item{22, 1, "ni3 hao3 ma5", "", "", "你好 ma5"},
             Item{23, 2, "ni3, \"hao3\"", "", ""}};
  t.raters = {Rater{3, "rater.a", 1, 0}};
  t.repetitions = 3;
  std::vector<Answer> answers;
  const auto add = [&](std::int64_t item, int score, int ms) {
    Answer a;
    a.id = static_cast<std::int64_t>(answers.size()) + 1;
    a.rater_id = 3;
    a.trial = static_cast<int>(answers.size());
    a.item_id = item;
    a.condition = {View::both, Model::fitted};
    a.score = score;
    a.response_ms = ms;
    answers.push_back(a);
  };
  add(21, 5, 100);
  add(21, 4, 200);
  add(21, 3, 600);
  add(22, 2, 50);
  const Results r = results(t, answers);
  EXPECT_EQ(r.expected, 9);
  const RatingSummary& first = r.items[0].overall.ratings;
  EXPECT_EQ(first.count, 3);
  EXPECT_DOUBLE_EQ(first.mean, 4.0);
  EXPECT_DOUBLE_EQ(first.sd, 1.0);
  EXPECT_EQ(first.histogram, (std::array<int, 5>{0, 0, 1, 1, 1}));
  EXPECT_DOUBLE_EQ(r.items[0].overall.mean_response_ms, 300.0);
  EXPECT_EQ(r.items[1].overall.ratings.count, 1);
  EXPECT_TRUE(r.items[2].overall.empty());
  EXPECT_DOUBLE_EQ(r.overall.ratings.mean, 3.5) << "Table 3's overall: the mean of every score";
  // (5-3.5)^2 + (4-3.5)^2 + (3-3.5)^2 + (2-3.5)^2 = 5, over n - 1 = 3.
  EXPECT_NEAR(r.overall.ratings.sd, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(results_csv(t, r),
            "item,text,reference,recording,view,model,count,mean,sd,score_1,score_2,score_3,score_4,score_5,mean_response_ms,text_read,"
            "text_hanzi\r\n"
            "1,zhi1 shi4,recording,lab_001,both,fitted,3,4.000,1.000,0,0,1,1,1,300.0,知识 zhī shì,知识\r\n"
            "2,ni3 hao3 ma5,audio,,both,fitted,1,2.000,,0,1,0,0,0,50.0,你好 nǐ hǎo ma,你好 ma5\r\n"
            "3,\"ni3, \"\"hao3\"\"\",audio,,both,fitted,0,,,,,,,,,\"ni3, \"\"hao3\"\"\",\r\n"
            "1,zhi1 shi4,recording,lab_001,all,,3,4.000,1.000,0,0,1,1,1,300.0,知识 zhī shì,知识\r\n"
            "2,ni3 hao3 ma5,audio,,all,,1,2.000,,0,1,0,0,0,50.0,你好 nǐ hǎo ma,你好 ma5\r\n"
            "3,\"ni3, \"\"hao3\"\"\",audio,,all,,0,,,,,,,,,\"ni3, \"\"hao3\"\"\",\r\n"
            "all,,,,both,fitted,4,3.500,1.291,0,1,1,1,1,237.5,,\r\n"
            "all,,,,all,all,4,3.500,1.291,0,1,1,1,1,237.5,,\r\n");
}

// The CSV's count is the summary's count, as in the JSON: a score off the scale (which the store never takes) is
// not one of them.
TEST(Results, RatingCsvCountIsTheScoresCounted) {
  perception::Test t;
  t.id = 9;
  t.kind = TestKind::rating;
  t.views = {View::both};
  t.models = {Model::fitted};
  t.items = {Item{21, 0, "ma1", "", ""}};
  t.raters = {Rater{3, "rater.a", 1, 0}};
  std::vector<Answer> answers(2);
  for (std::size_t i = 0; i < answers.size(); ++i) {
    answers[i].id = static_cast<std::int64_t>(i) + 1;
    answers[i].rater_id = 3;
    answers[i].item_id = 21;
    answers[i].condition = {View::both, Model::fitted};
    answers[i].response_ms = 10;
  }
  answers[0].score = 4;
  answers[1].score = 9;
  const Results r = results(t, answers);
  EXPECT_EQ(r.overall.ratings.count, 1);
  const std::string csv = results_csv(t, r);
  EXPECT_NE(csv.find("\r\nall,,,,all,all,1,4.000,,0,0,0,1,0,10.0,,\r\n"), std::string::npos) << csv;
}

TEST(Results, CsvFieldsAreQuotedAsRfc4180Says) {
  EXPECT_EQ(csv_field("plain 知识"), "plain 知识");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
}

TEST(Results, CsvFieldsThatASpreadsheetWouldRunAreText) {
  EXPECT_EQ(csv_field("=HYPERLINK(\"http://x\")"), "\"'=HYPERLINK(\"\"http://x\"\")\"");
  EXPECT_EQ(csv_field("+1"), "'+1");
  EXPECT_EQ(csv_field("-2+3"), "'-2+3");
  EXPECT_EQ(csv_field("@SUM(A1)"), "'@SUM(A1)");
  EXPECT_EQ(csv_field("\tx"), "'\tx");
  EXPECT_EQ(csv_field("\rx"), "\"'\rx\"");
  EXPECT_EQ(csv_field("a=b"), "a=b") << "only a field's first character counts";
  // In both exports: a rater named like a formula.
  perception::Test t = pair_test();
  t.raters[0].name = "=cmd|' /C calc'!A0";
  const std::string answers = answers_csv(t, pair_answers());
  EXPECT_NE(answers.find(",'=cmd|' /C calc'!A0,"), std::string::npos) << answers;
  EXPECT_EQ(answers.find(",=cmd"), std::string::npos);
  t.items[0].a = "@zhi1";
  const std::string figures = results_csv(t, results(t, pair_answers()));
  EXPECT_NE(figures.find("\r\n1,'@zhi1,zi1,front,cm,"), std::string::npos) << figures;
}

}  // namespace
}  // namespace fayin::perception
