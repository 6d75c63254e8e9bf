#include "blendmetric/rig/rig.h"

#include <gtest/gtest.h>

#include "blendmetric/io/input_error.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

TEST(Rig, BlendIsEquationOne) {
  const Rig rig = testing::sphere_rig(2);
  Eigen::VectorXd w(3);
  w << 0.3, 0.2, 0.1;
  const Positions f = blend(rig, w);
  // Recompute f = b0 + sum w_k (b_k - b0) from the targets at weight 1.
  Positions expected = rig.neutral.vertices;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(3);
    e[k] = 1;
    expected += w[k] * (blend(rig, e) - rig.neutral.vertices);
  }
  EXPECT_LT((f - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(blend(rig, Eigen::VectorXd::Zero(3)), rig.neutral.vertices);
}

TEST(Rig, ConstraintChecks) {
  Rig rig = testing::sphere_rig(1);
  Eigen::VectorXd w(3);
  w << 0.5, 0.4, 0.2;  // sum 1.1
  EXPECT_THROW(check_weights(rig, w, "--weights"), InputError);
  rig.constraint = WeightConstraint::kBox;
  EXPECT_NO_THROW(check_weights(rig, w, "--weights"));
  w[0] = 1.2;
  EXPECT_THROW(check_weights(rig, w, "--weights"), InputError);
  EXPECT_THROW(check_weights(rig, Eigen::VectorXd::Zero(2), "--weights"), InputError);
  w[0] = std::nan("");
  EXPECT_THROW(check_weights(rig, w, "--weights"), InputError);
}

TEST(Rig, SimplexProjectionIsTheNearestFeasiblePoint) {
  Rig rig = testing::sphere_rig(1);
  Eigen::VectorXd w(3);
  w << 0.9, 0.6, -0.2;
  const Eigen::VectorXd p = project_weights(rig, w);
  // Known answer: drop the negative, then shift the other two equally to sum 1.
  EXPECT_NEAR(p[0], 0.65, 1e-12);
  EXPECT_NEAR(p[1], 0.35, 1e-12);
  EXPECT_NEAR(p[2], 0.0, 1e-12);
  Eigen::VectorXd inside(3);
  inside << 0.2, 0.3, 0.1;
  EXPECT_EQ(project_weights(rig, inside), inside);
}

}  // namespace
}  // namespace blendmetric
