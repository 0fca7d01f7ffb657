#pragma once
// The numbers of the paper's two perception tests (§5), as pure functions: a discrimination rate with its
// binomial confidence interval (Table 2), the summary of 1-5 ratings (Table 3), and the seeded order of a
// rater's trials, so that a test is randomized per rater and yet reproducible and resumable from its seed.
// Issue 8 builds the tests' store, routes and pages on these.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace fayin::perception {

// z for a two-sided 95 % interval.
inline constexpr double kZ95 = 1.959963984540054;

// successes of trials, with the Wilson score interval (which, unlike the normal approximation, stays inside
// [0, 1] and is sound for the small counts of a clinic's raters). trials 0: rate, low and high are 0 and
// empty is true, so that a page says "no answers yet" instead of showing 0 %.
struct Proportion {
  int successes = 0;
  int trials = 0;
  double rate = 0.0;
  double low = 0.0;
  double high = 0.0;
  bool empty = true;
};

// successes must lie in 0..trials (clamped otherwise).
Proportion wilson_interval(int successes, int trials, double z = kZ95);

// The rating scale of Table 3, 1 (poor) to 5 (very good), in the paper's words.
inline constexpr int kMinScore = 1;
inline constexpr int kMaxScore = 5;
std::string_view score_name_zh(int score);  // 较差 一般 良好 较好 很好; "" outside 1-5
std::string_view score_name_en(int score);  // poor, fair, good, quite good, very good; "" outside 1-5

// Scores outside 1-5 are not counted (ignored). count 0: empty, mean and sd 0.
struct RatingSummary {
  int count = 0;
  double mean = 0.0;
  double sd = 0.0;                         // sample standard deviation (n - 1); 0 for one score
  std::array<int, kMaxScore> histogram{};  // histogram[s - 1]: how many gave s
  bool empty = true;
};

RatingSummary summarize_ratings(std::span<const int> scores);

// One trial of a rater's sequence: which item (index into the test's items), which repetition, and for a
// discrimination trial whether the pair's second text plays first.
struct Trial {
  int item = 0;
  int repetition = 0;
  bool swapped = false;
};

// Every item × repetitions, shuffled by seed (Fisher-Yates over splitmix64, so the same seed gives the same
// order on every machine and library), each trial's swap drawn from the same stream. items 0 or
// repetitions < 1: none.
std::vector<Trial> trial_order(int items, int repetitions, std::uint64_t seed);

}  // namespace fayin::perception
