// Properties of eqs. 1–3: each dominance equals alpha at its key time and epsilon at its segment's start
// and end; it falls monotonically away from the key; eq. 1's amplitudes are as printed.
#include "synth/dominance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fayin::synth {
namespace {

constexpr double kTol = 1e-12;

// Above the floor (alpha >= 1.5 epsilon), eq. 3 itself.
TEST(Dominance, EqualsAlphaAtKeyAndEpsilonAtBoundaries) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> alpha_dist(0.25, 1.0);
  std::uniform_real_distribution<double> len_dist(0.02, 0.5);
  std::uniform_real_distribution<double> frac_dist(0.1, 0.9);
  for (const CoarticulationParams params : {CoarticulationParams{}, CoarticulationParams{1.0, 0.3}, CoarticulationParams{3.0, 0.1}}) {
    for (int i = 0; i < 200; ++i) {
      const double alpha = std::max(alpha_dist(rng), kMinRateRatio * params.epsilon + 0.01);
      const double start = len_dist(rng);
      const double end = start + len_dist(rng);
      const double key = start + frac_dist(rng) * (end - start);
      const DominanceShape d = make_dominance(alpha, start, key, end, params);
      EXPECT_NEAR(dominance_at(d, key), alpha, kTol);
      EXPECT_NEAR(dominance_at(d, start), params.epsilon, 1e-9);
      EXPECT_NEAR(dominance_at(d, end), params.epsilon, 1e-9);
    }
  }
}

TEST(Dominance, FallsMonotonicallyAwayFromKey) {
  const DominanceShape d = make_dominance(0.9, 0.1, 0.16, 0.3, {});
  double previous = dominance_at(d, 0.16);
  for (double t = 0.161; t < 1.0; t += 0.001) {
    const double v = dominance_at(d, t);
    EXPECT_LE(v, previous);
    previous = v;
  }
  previous = dominance_at(d, 0.16);
  for (double t = 0.159; t > -0.5; t -= 0.001) {
    const double v = dominance_at(d, t);
    EXPECT_LE(v, previous);
    previous = v;
  }
}

TEST(Dominance, AsymmetricSegmentUsesThetaGBeforeAndThetaDAfterKey) {
  // Key close to the start: the rise (theta_g) must be steeper than the fall (theta_d).
  const DominanceShape d = make_dominance(1.0, 0.0, 0.02, 0.2, {});
  EXPECT_GT(d.theta_before, d.theta_after);
  EXPECT_NEAR(d.theta_before, std::log(1.0 / 0.22) / std::pow(0.02, 2), 1e-6);
  EXPECT_NEAR(d.theta_after, std::log(1.0 / 0.22) / std::pow(0.18, 2), 1e-6);
}

TEST(Dominance, AmplitudeBelowTheFloorFallsToItsShareOfTheFloorAtTheBoundary) {
  const CoarticulationParams params;
  const DominanceShape d = make_dominance(0.1, 0.0, 0.1, 0.2, params);
  EXPECT_NEAR(dominance_at(d, 0.1), 0.1, kTol);
  EXPECT_NEAR(dominance_at(d, 0.0), 0.1 / kMinRateRatio, 1e-12);
  EXPECT_NEAR(dominance_at(d, 0.2), 0.1 / kMinRateRatio, 1e-12);
}

// The first reading clamped theta at alpha <= epsilon only: 0.221 gave a flat dominance, 0.219 a sharp one.
TEST(Dominance, Eq3IsContinuousInAlpha) {
  const CoarticulationParams params;
  for (const double at : {params.epsilon, kMinRateRatio * params.epsilon}) {
    const double below = solve_theta(at - 1e-6, params.epsilon, 0.1, params.c);
    const double above = solve_theta(at + 1e-6, params.epsilon, 0.1, params.c);
    EXPECT_NEAR(below, above, 1e-3 * std::max(1.0, above)) << "alpha " << at;
  }
  // Above the floor eq. 3 holds: D = epsilon at the boundary.
  const DominanceShape d = make_dominance(0.35, 0.0, 0.1, 0.2, params);
  EXPECT_NEAR(dominance_at(d, 0.0), params.epsilon, 1e-12);
}

TEST(Dominance, ZeroLengthSideStaysFinite) {
  const DominanceShape d = make_dominance(1.0, 0.1, 0.1, 0.2, {});
  EXPECT_TRUE(std::isfinite(d.theta_before));
  EXPECT_EQ(dominance_at(d, 0.1), 1.0);
  EXPECT_TRUE(std::isfinite(dominance_at(d, 0.05)));
}

TEST(PaperAmplitudes, MaximumGetsOneOthersTheirRelativeShortfall) {
  const std::vector<double> norms = {2.0, 8.0, 6.0, 0.0};
  const std::vector<double> alpha = paper_amplitudes(norms);
  ASSERT_EQ(alpha.size(), 4u);
  EXPECT_DOUBLE_EQ(alpha[0], 0.75);  // (8 - 2) / 8, eq. 1
  EXPECT_DOUBLE_EQ(alpha[1], 1.0);   // the maximum
  EXPECT_DOUBLE_EQ(alpha[2], 0.25);
  EXPECT_DOUBLE_EQ(alpha[3], 1.0);  // zero displacement: (8 - 0) / 8
}

TEST(PaperAmplitudes, AllZeroNormsGiveOne) {
  const std::vector<double> norms = {0.0, 0.0};
  for (double a : paper_amplitudes(norms)) EXPECT_EQ(a, 1.0);
  EXPECT_TRUE(paper_amplitudes({}).empty());
}

}  // namespace
}  // namespace fayin::synth
