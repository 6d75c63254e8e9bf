#include "render/scalar_range.h"

#include <gtest/gtest.h>

#include <cmath>

namespace blendmetric::render {
namespace {

TEST(ScalarRange, QuantilesInterpolateBetweenOrderStatistics) {
  Eigen::VectorXd v(100);
  for (int i = 0; i < 100; ++i) v[i] = 100 - i;  // 1..100, in reverse
  const ScalarRange r = robust_range(v, false, 0.02);
  // Position 0.02 * 99 = 1.98 between the 2nd and 3rd smallest (2 and 3).
  EXPECT_NEAR(r.min, 2.98, 1e-12);
  EXPECT_NEAR(r.max, 98.02, 1e-12);
  const ScalarRange full = robust_range(v, false, 0.0);
  EXPECT_EQ(full.min, 1.0);
  EXPECT_EQ(full.max, 100.0);
}

TEST(ScalarRange, SymmetricRangeIsCentredOnZeroAndIgnoresNonFinite) {
  Eigen::VectorXd v(5);
  v << -4, 1, 2, NAN, INFINITY;
  const ScalarRange r = robust_range(v, true, 0.0);
  EXPECT_EQ(r.min, -4.0);
  EXPECT_EQ(r.max, 4.0);
}

TEST(ScalarRange, DegenerateInputsGiveAUsableRange) {
  EXPECT_EQ(robust_range(Eigen::VectorXd(), false).max, 1.0);
  const ScalarRange c = robust_range(Eigen::VectorXd::Constant(7, 3.0), false);
  EXPECT_EQ(c.min, 2.5);
  EXPECT_EQ(c.max, 3.5);
}

}  // namespace
}  // namespace blendmetric::render
