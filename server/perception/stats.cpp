#include "perception/stats.hpp"

#include <algorithm>
#include <cmath>

namespace fayin::perception {
namespace {

constexpr std::array<std::string_view, kMaxScore> kNamesZh = {"较差", "一般", "良好", "较好", "很好"};
constexpr std::array<std::string_view, kMaxScore> kNamesEn = {"poor", "fair", "good", "quite good", "very good"};

// splitmix64: a small generator whose every output is defined by the seed alone.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, bound), bound >= 1, without modulo bias (rejection of the short last interval).
  std::uint64_t below(std::uint64_t bound) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % bound;
    for (;;)
      if (const std::uint64_t x = next(); x < limit) return x % bound;
  }

 private:
  std::uint64_t state_;
};

bool in_scale(int score) { return score >= kMinScore && score <= kMaxScore; }

}  // namespace

Proportion wilson_interval(int successes, int trials, double z) {
  Proportion p;
  if (trials <= 0) return p;
  p.trials = trials;
  p.successes = std::clamp(successes, 0, trials);
  p.empty = false;
  const double n = trials;
  p.rate = p.successes / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = (p.rate + z2 / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p.rate * (1.0 - p.rate) / n + z2 / (4.0 * n * n)) / denominator;
  p.low = std::max(0.0, centre - half);
  p.high = std::min(1.0, centre + half);
  return p;
}

std::string_view score_name_zh(int score) { return in_scale(score) ? kNamesZh[static_cast<std::size_t>(score - 1)] : ""; }
std::string_view score_name_en(int score) { return in_scale(score) ? kNamesEn[static_cast<std::size_t>(score - 1)] : ""; }

RatingSummary summarize_ratings(std::span<const int> scores) {
  RatingSummary r;
  double sum = 0.0;
  for (int s : scores) {
    if (!in_scale(s)) continue;
    ++r.count;
    ++r.histogram[static_cast<std::size_t>(s - 1)];
    sum += s;
  }
  if (r.count == 0) return r;
  r.empty = false;
  r.mean = sum / r.count;
  if (r.count > 1) {
    double squares = 0.0;
    for (int s : scores)
      if (in_scale(s)) squares += (s - r.mean) * (s - r.mean);
    r.sd = std::sqrt(squares / (r.count - 1));
  }
  return r;
}

std::vector<Trial> trial_order(int items, int repetitions, std::uint64_t seed) {
  std::vector<Trial> trials;
  if (items <= 0 || repetitions < 1) return trials;
  trials.reserve(static_cast<std::size_t>(items) * static_cast<std::size_t>(repetitions));
  for (int rep = 0; rep < repetitions; ++rep)
    for (int item = 0; item < items; ++item) trials.push_back({item, rep, false});
  SplitMix random(seed);
  for (std::size_t i = trials.size(); i > 1; --i) std::swap(trials[i - 1], trials[random.below(i)]);
  for (Trial& t : trials) t.swapped = (random.next() >> 63) != 0;
  return trials;
}

}  // namespace fayin::perception
