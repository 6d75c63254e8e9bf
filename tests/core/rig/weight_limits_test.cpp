#include "blendmetric/rig/weight_limits.h"

#include <gtest/gtest.h>

#include "support/test_rigs.h"

namespace blendmetric {
namespace {

Rig two_targets(WeightConstraint c) {
  Rig rig;
  rig.target_names = {"a", "b"};
  rig.constraint = c;
  return rig;
}

TEST(WeightLimits, BoxProjectionClampsToEachTargetsLimits) {
  const Rig rig = two_targets(WeightConstraint::kBox);
  WeightLimits l = WeightLimits::full(rig);
  l.upper[0] = 0.4;
  l.lock(1, 0.7);
  const Eigen::VectorXd p = project_weights(rig, l, Eigen::Vector2d(0.9, 0.1));
  EXPECT_EQ(p, Eigen::Vector2d(0.4, 0.7));
  EXPECT_EQ(l.num_locked(), 1);
}

TEST(WeightLimits, SimplexProjectionMatchesTheHandSolvedKktPoint) {
  const Rig rig = two_targets(WeightConstraint::kSimplex);
  // Without limits: (0.8, 0.8) -> (0.5, 0.5), the closest point of sum = 1.
  EXPECT_TRUE(project_weights(rig, WeightLimits::full(rig), Eigen::Vector2d(0.8, 0.8))
                  .isApprox(Eigen::Vector2d(0.5, 0.5), 1e-14));
  // lower (0.3, 0), upper (1, 0.4): clamp(0.9 - tau) with tau = 0.3 gives (0.6, 0.4),
  // sum 1 (b sits at its upper limit, a takes the rest).
  WeightLimits l = WeightLimits::full(rig);
  l.lower[0] = 0.3;
  l.upper[1] = 0.4;
  EXPECT_TRUE(project_weights(rig, l, Eigen::Vector2d(0.9, 0.9))
                  .isApprox(Eigen::Vector2d(0.6, 0.4), 1e-12));
  // Inside already: unchanged.
  EXPECT_EQ(project_weights(rig, l, Eigen::Vector2d(0.35, 0.2)), Eigen::Vector2d(0.35, 0.2));
}

TEST(WeightLimits, InvalidLimitsNameTheTargetAndTheRule) {
  const Rig rig = two_targets(WeightConstraint::kSimplex);
  WeightLimits l = WeightLimits::full(rig);
  EXPECT_EQ(l.invalid(rig), "");
  l.upper[1] = 1.5;
  EXPECT_EQ(l.invalid(rig), "limits: target 'b' outside the rig's [0, 1]");
  l = WeightLimits::full(rig);
  l.lock(0, 0.7);
  l.lock(1, 0.6);
  EXPECT_EQ(l.invalid(rig).rfind("limits: the lower limits sum to 1.3", 0), 0u) << l.invalid(rig);
  EXPECT_EQ(l.invalid(two_targets(WeightConstraint::kBox)), "");
  WeightLimits short_limits{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
  EXPECT_EQ(short_limits.invalid(rig), "limits: expected 2 targets, got 1");
}

}  // namespace
}  // namespace blendmetric
