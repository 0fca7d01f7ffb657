// Sibson coordinates on scattered controls: partition of unity, non-negativity, interpolation at the
// controls, linear precision, and the fallbacks outside the hull.
#include "deform/sibson_weights.hpp"

#include <gtest/gtest.h>

#include <random>

namespace fayin::deform {
namespace {

Points cube_controls() {
  Points c(12, 3);
  c << -10, -10, -10, 10, -10, -10, -10, 10, -10, 10, 10, -10, -10, -10, 10, 10, -10, 10, -10, 10, 10, 10, 10, 10,  //
      1, 2, 3, -3, 1, -2, 4, -4, 0, -2, -3, 5;
  return c;
}

Points random_points(int n, double half, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  Points p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << u(rng), u(rng), u(rng);
  return p;
}

TEST(SibsonWeights, RowsArePartitionsOfUnityAndNonNegative) {
  auto w = sibson_weights(cube_controls(), random_points(500, 9.5, 1));
  ASSERT_TRUE(w) << w.error().message;
  for (int r = 0; r < w->weights.rows(); ++r) {
    double sum = 0;
    for (Weights::InnerIterator it(w->weights, r); it; ++it) {
      EXPECT_GE(it.value(), 0.0);
      sum += it.value();
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << "row " << r;
  }
}

TEST(SibsonWeights, ReproducesLinearFunctionsInsideTheHull) {
  // Sibson (and barycentric) coordinates have linear precision: sum_i w_i p_i = q.
  const Points controls = cube_controls();
  const Points points = random_points(500, 9.5, 2);
  auto w = sibson_weights(controls, points);
  ASSERT_TRUE(w);
  const Points reproduced = w->weights * controls;
  EXPECT_LT((reproduced - points).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(w->nearest_count, 0u);
}

TEST(SibsonWeights, AControlPointGetsExactlyItsOwnWeight) {
  const Points controls = cube_controls();
  auto w = sibson_weights(controls, controls);
  ASSERT_TRUE(w);
  for (int r = 0; r < controls.rows(); ++r) {
    EXPECT_EQ(w->weights.row(r).nonZeros(), 1);
    EXPECT_EQ(w->weights.coeff(r, r), 1.0);
  }
}

TEST(SibsonWeights, PointsOutsideTheHullFallBackToTheNearestControl) {
  Points outside(2, 3);
  outside << 30, 0, 0, 0, -25, 11;
  auto w = sibson_weights(cube_controls(), outside);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->nearest_count, 2u);
  EXPECT_EQ(w->source[0], CoordinateSource::nearest);
  EXPECT_EQ(w->weights.coeff(0, 7) + w->weights.coeff(0, 5) + w->weights.coeff(0, 1) + w->weights.coeff(0, 3), 1.0);
  EXPECT_TRUE(Eigen::MatrixXd(w->weights).allFinite());
}

TEST(SibsonWeights, RejectsCoplanarAndCoincidentControls) {
  Points flat(5, 3);
  flat << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 3, 0;
  auto w = sibson_weights(flat, Points::Zero(1, 3));
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find("coplanar"), std::string::npos);
  Points twice = cube_controls();
  twice.row(9) = twice.row(8);
  auto w2 = sibson_weights(twice, Points::Zero(1, 3));
  ASSERT_FALSE(w2);
  EXPECT_NE(w2.error().message.find("coincide"), std::string::npos);
}

TEST(SibsonWeights, ReportsProgressUpToTheTotal) {
  std::size_t last = 0, total = 0;
  auto w = sibson_weights(cube_controls(), random_points(5000, 9, 3), [&](std::size_t d, std::size_t t) {
    EXPECT_GT(d, last);
    last = d;
    total = t;
  });
  ASSERT_TRUE(w);
  EXPECT_EQ(last, 5000u);
  EXPECT_EQ(total, 5000u);
}

}  // namespace
}  // namespace fayin::deform
