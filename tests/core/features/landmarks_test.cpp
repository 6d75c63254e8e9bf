#include "blendmetric/features/landmarks.h"

#include <gtest/gtest.h>

#include "support/test_rigs.h"

namespace blendmetric {
namespace {

TEST(Landmarks, VarianceMatchesDefinition) {
  const Rig rig = testing::sphere_rig(2);
  const UnitBoxTransform t{Eigen::RowVector3d::Zero(), 1.0};
  const Eigen::VectorXd var = displacement_variance(rig, t);
  // A vertex with z > 0.8 and x, y <= 0.5 is moved only by lift_z by 0.05: samples
  // {0, 0, 0, 0.05} along z -> variance = mean(d^2) - mean(d)^2 = 0.05^2/4 - (0.05/4)^2.
  int checked = 0;
  for (int i = 0; i < rig.num_vertices(); ++i) {
    const auto p = rig.neutral.vertices.row(i);
    if (p[2] > 0.8 && p[0] <= 0.5 && p[1] <= 0.5) {
      EXPECT_NEAR(var[i], 0.0025 / 4 - std::pow(0.05 / 4, 2), 1e-15);
      ++checked;
    }
    if (p[2] < 0 && p[0] <= 0.5 && p[1] <= 0.5) {
      EXPECT_EQ(var[i], 0.0);
    }
  }
  EXPECT_GT(checked, 0);
  // Scaling the rig by s scales the variance by s^2.
  const Eigen::VectorXd var2 =
      displacement_variance(rig, UnitBoxTransform{Eigen::RowVector3d::Zero(), 2.0});
  EXPECT_NEAR((var2 - 4 * var).cwiseAbs().maxCoeff(), 0.0, 1e-15);
}

TEST(Landmarks, RulesSelectTopVerticesOnly) {
  const Rig rig = testing::sphere_rig(2);
  const UnitBoxTransform t{Eigen::RowVector3d::Zero(), 1.0};
  const Eigen::VectorXd var = displacement_variance(rig, t);
  LandmarkOptions top;
  top.count = 10;
  const auto l = select_landmarks(rig, t, {}, top);
  ASSERT_EQ(l.size(), 10u);
  double min_selected = 1e9;
  for (int i : l) min_selected = std::min(min_selected, var[i]);
  int above = 0;
  for (int i = 0; i < rig.num_vertices(); ++i) above += var[i] > min_selected;
  EXPECT_LE(above, 10);
  LandmarkOptions thr;
  thr.threshold = min_selected * 0.999;
  EXPECT_GE(select_landmarks(rig, t, {}, thr).size(), 10u);
  // The default share never picks vertices that do not move.
  for (int i : select_landmarks(rig, t, {}, LandmarkOptions{})) EXPECT_GT(var[i], 0.0);
  // Restricted to candidates.
  const auto c = select_landmarks(rig, t, {0, 1, 2, 3}, top);
  for (int i : c) EXPECT_LT(i, 4);
}

}  // namespace
}  // namespace blendmetric
