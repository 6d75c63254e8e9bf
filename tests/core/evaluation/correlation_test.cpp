#include "blendmetric/evaluation/correlation.h"

#include <gtest/gtest.h>

namespace blendmetric {
namespace {

TEST(Correlation, PearsonAndSpearmanAgainstHandComputedValues) {
  Eigen::VectorXd x(5), y(5);
  x << 1, 2, 3, 4, 5;
  y << 2, 4, 5, 4, 5;
  // By hand: sum dx dy = 6, sum dx^2 = 10, sum dy^2 = 6 -> r = 6 / sqrt(60).
  EXPECT_NEAR(pearson(x, y), 6 / std::sqrt(60.0), 1e-15);
  // Ranks of y with ties averaged: 1, 2.5, 4.5, 2.5, 4.5 -> rho = 7 / sqrt(90).
  Eigen::VectorXd ry(5);
  ry << 1, 2.5, 4.5, 2.5, 4.5;
  EXPECT_EQ(average_ranks(y), ry);
  EXPECT_NEAR(spearman(x, y), 7 / std::sqrt(90.0), 1e-15);
  // Monotone but non-linear: Spearman 1, Pearson below 1.
  const Eigen::VectorXd cube = x.array().cube();
  EXPECT_NEAR(spearman(x, cube), 1.0, 1e-15);
  EXPECT_LT(pearson(x, cube), 0.99);
  EXPECT_NEAR(pearson(x, -2 * x), -1.0, 1e-15);
  EXPECT_EQ(pearson(x, Eigen::VectorXd::Constant(5, 3.0)), 0.0);
}

TEST(Correlation, UpperTriangleRowByRow) {
  Eigen::MatrixXd m(3, 3);
  m << 0, 1, 2, 1, 0, 3, 2, 3, 0;
  Eigen::VectorXd u(3);
  u << 1, 2, 3;
  EXPECT_EQ(upper_triangle(m), u);
}

}  // namespace
}  // namespace blendmetric
