#include "blendmetric/render/scalar_range.h"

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

TEST(ScalarRange, DegenerateInputsAreFlatNotAnInventedScale) {
  const ScalarRange empty = robust_range(Eigen::VectorXd(), false);
  EXPECT_TRUE(empty.flat);
  const ScalarRange c = robust_range(Eigen::VectorXd::Constant(7, 3.0), false);
  EXPECT_TRUE(c.flat);
  EXPECT_EQ(c.value, 3.0);
  EXPECT_EQ(c.min, 3.0);  // the constant maps to the low end of the colour map
  EXPECT_EQ(color_bar_labels(c), (std::vector<std::string>{"constant 3"}));
}

TEST(ScalarRange, RoundingNoiseBelowTheResolutionIsNoDifference) {
  // A distance field after an exact fit: float rounding of a face of size 1.
  Eigen::VectorXd noise(1000);
  for (int i = 0; i < 1000; ++i) noise[i] = 1e-7 * ((i * 7919) % 1000) / 1000.0;
  const ScalarRange r = robust_range(noise, false, 0.02, 1e-6);
  EXPECT_TRUE(r.flat);
  EXPECT_EQ(color_bar_labels(r), (std::vector<std::string>{"no difference"}));
  // Without a resolution the same values are a field of their own.
  EXPECT_FALSE(robust_range(noise, false, 0.02, 0.0).flat);
  // A zero signed field is centred, not an invented -0.5..0.5.
  const ScalarRange z = robust_range(Eigen::VectorXd::Zero(10), true, 0.02, 1e-6);
  EXPECT_TRUE(z.flat);
  EXPECT_DOUBLE_EQ(z.max, 1e-6);
  EXPECT_EQ(color_bar_labels(z), (std::vector<std::string>{"no difference"}));
  // One real change above the resolution is not flat, even where the quantiles coincide.
  Eigen::VectorXd spike = Eigen::VectorXd::Zero(1000);
  spike[3] = 0.01;
  const ScalarRange s = robust_range(spike, false, 0.02, 1e-6);
  EXPECT_FALSE(s.flat);
  EXPECT_EQ(s.min, 0.0);
  EXPECT_EQ(s.max, 0.01);
}

TEST(ScalarRange, SharedRangeCoversBothFieldsAndLabelsReadTopToBottom) {
  Eigen::VectorXd a(3), b(3);
  a << 0, 1, 2;
  b << 1, 3, 4;
  const ScalarRange r = shared_robust_range({&a, &b}, false, 0.0);
  EXPECT_EQ(r.min, 0.0);
  EXPECT_EQ(r.max, 4.0);
  EXPECT_EQ(color_bar_labels(r), (std::vector<std::string>{"4", "2", "0"}));
}

}  // namespace
}  // namespace blendmetric::render
