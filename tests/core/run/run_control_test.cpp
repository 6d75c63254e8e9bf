#include "blendmetric/run/run_control.h"

#include <gtest/gtest.h>

#include <vector>

#include "blendmetric/evaluation/experiment_pipeline.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/sample_face.h"
#include "blendmetric/run/termination.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

TEST(RunControl, APartMapsItsProgressIntoItsShareAndCanRenameTheStage) {
  std::vector<std::pair<std::string, double>> seen;
  RunControl outer;
  outer.progress = [&](const std::string& s, double f) { seen.emplace_back(s, f); };
  const RunControl part = outer.part(0.2, 0.6, "evaluation");
  part.report("evaluate", 0.0);
  part.report("evaluate", 0.5);
  part.report("evaluate", 1.0);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[1].first, "evaluation");
  EXPECT_DOUBLE_EQ(seen[0].second, 0.2);
  EXPECT_DOUBLE_EQ(seen[1].second, 0.4);
  EXPECT_DOUBLE_EQ(seen[2].second, 0.6);
  std::atomic<bool> cancel{false};
  outer.cancel = &cancel;
  EXPECT_FALSE(outer.part(0, 1).cancelled());
  cancel = true;
  EXPECT_TRUE(outer.part(0, 1).cancelled());
  EXPECT_STREQ(to_string(Termination::kIterationLimit), "iteration limit");
}

TEST(RunControl, ACancelledExperimentWritesNothing) {
  testing::TempDir dir;
  std::atomic<bool> cancel{true};
  RunControl control;
  control.cancel = &cancel;
  EXPECT_THROW(run_experiment(make_sample_face(), ExperimentOptions{}, dir / "report", control),
               Cancelled);
  EXPECT_FALSE(std::filesystem::exists(dir / "report"));
}

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

TEST(RunControl, ADistanceMatrixReportsEachExpressionAndStopsWhenCancelled) {
  const Rig rig = make_sample_face();
  const Eigen::MatrixXd w = Eigen::MatrixXd::Identity(5, 5) * 0.5;
  std::vector<double> seen;
  RunControl control;
  control.progress = [&](const std::string& stage, double f) {
    EXPECT_EQ(stage, "features");
    seen.push_back(f);
  };
  const Eigen::MatrixXd d = distance_matrix(rig, w, "default", {}, nullptr, control);
  EXPECT_EQ(d.rows(), 5);
  EXPECT_EQ(seen, (std::vector<double>{0.2, 0.4, 0.6, 0.8, 1.0}));
  std::atomic<bool> cancel{true};
  control.cancel = &cancel;
  EXPECT_THROW(distance_matrix(rig, w, "default", {}, nullptr, control), Cancelled);
}

}  // namespace
}  // namespace blendmetric
