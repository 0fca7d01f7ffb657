// The perception tests' numbers (server/perception/stats.hpp) against values computed by hand (Python's
// math, the Wilson formula written out) and properties a shuffle must have.
#include "perception/stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

namespace fayin::perception {
namespace {

TEST(Wilson, MatchesTheFormulaWorkedByHand) {
  struct Case {
    int k, n;
    double low, high;
  };
  // Table 2's 0.85 over 20 answers, a perfect score, none, and small counts.
  for (const Case& c : {Case{17, 20, 0.639581, 0.947631}, Case{20, 20, 0.838875, 1.0}, Case{0, 10, 0.0, 0.277533},
                        Case{9, 10, 0.595850, 0.982124}, Case{1, 2, 0.094531, 0.905469}}) {
    const Proportion p = wilson_interval(c.k, c.n);
    EXPECT_FALSE(p.empty);
    EXPECT_DOUBLE_EQ(p.rate, static_cast<double>(c.k) / c.n);
    EXPECT_NEAR(p.low, c.low, 1e-6) << c.k << "/" << c.n;
    EXPECT_NEAR(p.high, c.high, 1e-6) << c.k << "/" << c.n;
    EXPECT_LE(p.low, p.rate);
    EXPECT_GE(p.high, p.rate);
  }
}

TEST(Wilson, NoAnswersIsEmptyNotZeroPercent) {
  const Proportion p = wilson_interval(0, 0);
  EXPECT_TRUE(p.empty);
  EXPECT_EQ(p.trials, 0);
  EXPECT_TRUE(wilson_interval(3, -1).empty);
  EXPECT_EQ(wilson_interval(12, 10).successes, 10) << "clamped to the trials";
}

TEST(Wilson, NarrowsAsAnswersGrow) {
  double previous = 1.0;
  for (int n : {10, 40, 160, 640}) {
    const Proportion p = wilson_interval(n * 9 / 10, n);
    EXPECT_LT(p.high - p.low, previous) << n;
    previous = p.high - p.low;
  }
}

TEST(Ratings, MeanSampleSpreadAndHistogram) {
  const std::vector<int> scores = {1, 2, 3, 4, 5, 5, 0, 6, -3};  // the last three are off the scale
  const RatingSummary r = summarize_ratings(scores);
  EXPECT_FALSE(r.empty);
  EXPECT_EQ(r.count, 6);
  EXPECT_NEAR(r.mean, 3.3333333333333335, 1e-12);
  EXPECT_NEAR(r.sd, 1.632993161855452, 1e-12);
  EXPECT_EQ(r.histogram, (std::array<int, 5>{1, 1, 1, 1, 2}));
  const std::vector<int> one = {4};
  EXPECT_EQ(summarize_ratings(one).sd, 0.0);
  EXPECT_TRUE(summarize_ratings(std::vector<int>{}).empty);
  EXPECT_TRUE(summarize_ratings(std::vector<int>{0, 9}).empty);
}

TEST(Ratings, TheScaleInThePapersWords) {
  EXPECT_EQ(score_name_zh(1), "较差");
  EXPECT_EQ(score_name_zh(5), "很好");
  EXPECT_EQ(score_name_en(1), "poor");
  EXPECT_EQ(score_name_en(5), "very good");
  EXPECT_EQ(score_name_zh(0), "");
  EXPECT_EQ(score_name_en(6), "");
}

TEST(TrialOrder, EveryItemAndRepetitionOnceInAnOrderTheSeedFixes) {
  const std::vector<Trial> a = trial_order(10, 3, 42);
  ASSERT_EQ(a.size(), 30u);
  std::set<std::pair<int, int>> seen;
  for (const Trial& t : a) {
    EXPECT_TRUE(seen.insert({t.item, t.repetition}).second) << t.item << "/" << t.repetition;
    EXPECT_GE(t.item, 0);
    EXPECT_LT(t.item, 10);
  }
  const std::vector<Trial> again = trial_order(10, 3, 42);
  const std::vector<Trial> other = trial_order(10, 3, 43);
  const auto same = [](const std::vector<Trial>& x, const std::vector<Trial>& y) {
    return std::equal(x.begin(), x.end(), y.begin(), y.end(), [](const Trial& p, const Trial& q) {
      return p.item == q.item && p.repetition == q.repetition && p.swapped == q.swapped;
    });
  };
  EXPECT_TRUE(same(a, again)) << "the stored seed gives the same order: a test can be resumed";
  EXPECT_FALSE(same(a, other)) << "another rater's seed gives another order";
  EXPECT_TRUE(trial_order(0, 3, 1).empty());
  EXPECT_TRUE(trial_order(3, 0, 1).empty());
}

// The order of one seed, worked out by a separate implementation of the same algorithm: the shuffle is defined by the seed alone
// (splitmix64, Fisher-Yates), not by the standard library, so a stored seed means the same order on every build.
TEST(TrialOrder, OneSeedsOrderIsFixedForever) {
  const std::vector<Trial> t = trial_order(4, 1, 7);
  std::vector<int> items;
  for (const Trial& x : t) items.push_back(x.item);
  const std::vector<Trial> again = trial_order(4, 1, 7);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(again[i].item, items[i]);
  EXPECT_EQ(items, (std::vector<int>{1, 2, 0, 3})) << "worked out by an independent splitmix64 + Fisher-Yates";
}

// Over many seeds each item lands in each position about equally often, and about half the trials are
// swapped: no position or side is favoured.
TEST(TrialOrder, PositionsAndSwapsAreBalancedOverSeeds) {
  constexpr int kItems = 5, kSeeds = 20000;
  std::map<std::pair<int, int>, int> at;  // (position, item) -> count
  int swapped = 0, trials = 0;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const std::vector<Trial> t = trial_order(kItems, 1, seed);
    for (int pos = 0; pos < kItems; ++pos) {
      ++at[{pos, t[static_cast<std::size_t>(pos)].item}];
      swapped += t[static_cast<std::size_t>(pos)].swapped ? 1 : 0;
      ++trials;
    }
  }
  const double expected = static_cast<double>(kSeeds) / kItems;  // 4000
  for (const auto& [cell, count] : at) EXPECT_NEAR(count, expected, 0.06 * expected) << cell.first << "," << cell.second;
  EXPECT_NEAR(static_cast<double>(swapped) / trials, 0.5, 0.02);
}

}  // namespace
}  // namespace fayin::perception
