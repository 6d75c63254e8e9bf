#include "blendmetric/evaluation/embedding.h"

#include <gtest/gtest.h>

namespace blendmetric {
namespace {

TEST(ClassicalMds, ReproducesAPlanarConfigurationUpToRigidMotion) {
  Eigen::MatrixXd P(6, 2);
  P << 0, 0, 3, 0, 3, 1, 0, 2, -1, 1, 1.5, 4;
  Eigen::MatrixXd D(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) D(i, j) = (P.row(i) - P.row(j)).norm();
  const Eigen::MatrixXd X = classical_mds(D, 2);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) EXPECT_NEAR((X.row(i) - X.row(j)).norm(), D(i, j), 1e-9);
  // Centred at the origin.
  EXPECT_NEAR(X.colwise().sum().norm(), 0.0, 1e-9);
}

TEST(ClassicalMds, CollinearPointsUseOneAxis) {
  Eigen::MatrixXd D(3, 3);
  D << 0, 1, 3, 1, 0, 2, 3, 2, 0;
  const Eigen::MatrixXd X = classical_mds(D, 2);
  EXPECT_NEAR(X.col(1).norm(), 0.0, 1e-7);
  EXPECT_NEAR(std::abs(X(0, 0) - X(2, 0)), 3.0, 1e-9);
}

}  // namespace
}  // namespace blendmetric
