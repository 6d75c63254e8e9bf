#include "blendmetric/metric/typical_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/sample_face.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

TEST(TypicalDistances, TranslationTargetIsItsShareOfVerticesTimesTheStepInUnitBoxUnits) {
  const Rig rig = testing::sphere_rig(2);  // push_x, pull_y, lift_z
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  const TypicalDistances t = typical_distances(rig, metric, metric_feature_options(metric, {}));
  ASSERT_EQ(t.euclidean.size(), 3u);
  // lift_z moves the vertices with z > 0.8 by 0.05 along z; the sphere's box side is 2.
  const Positions& p = rig.neutral.vertices;
  double moved = 0;
  for (Eigen::Index v = 0; v < p.rows(); ++v) moved += p(v, 2) > 0.8 ? 1 : 0;
  double side = 0;  // the largest side of the bounding box (about 2)
  for (int c = 0; c < 3; ++c) side = std::max(side, p.col(c).maxCoeff() - p.col(c).minCoeff());
  EXPECT_NEAR(t.euclidean[2], 0.05 * moved / static_cast<double>(p.rows()) / side, 1e-12);
  EXPECT_EQ(t.parametric, (std::vector<double>{1, 1, 1}));
  EXPECT_DOUBLE_EQ(t.median_parametric, 1.0);
  // Three values: the median is the middle one, for each measure.
  for (const auto* v : {&t.euclidean, &t.perceptual}) {
    std::vector<double> s = *v;
    std::sort(s.begin(), s.end());
    EXPECT_DOUBLE_EQ(v == &t.euclidean ? t.median_euclidean : t.median_perceptual, s[1]);
  }
}

TEST(TypicalDistances, EveryTargetOfTheSampleFaceHasAPerceptualDistanceAndTheMedianIsTheMiddle) {
  const Rig rig = make_sample_face();  // 5 targets
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  const TypicalDistances t = typical_distances(rig, metric, metric_feature_options(metric, {}));
  ASSERT_EQ(t.perceptual.size(), 5u);
  for (double d : t.perceptual) EXPECT_GT(d, 0);
  std::vector<double> s = t.perceptual;
  std::sort(s.begin(), s.end());
  EXPECT_DOUBLE_EQ(t.median_perceptual, s[2]);
}

// The run contract: progress per target up to 1, and a cancel stops it with Cancelled
// after the target in progress (no partial medians).
TEST(TypicalDistances, ReportsProgressPerTargetAndStopsWhenCancelled) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  std::vector<double> seen;
  std::atomic<bool> cancel{false};
  RunControl control;
  control.cancel = &cancel;
  control.progress = [&](const std::string& stage, double f) {
    EXPECT_EQ(stage, "targets");
    seen.push_back(f);
  };
  typical_distances(rig, metric, metric_feature_options(metric, {}), control);
  EXPECT_EQ(seen, (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  seen.clear();
  control.progress = [&](const std::string&, double f) {
    seen.push_back(f);
    if (f >= 0.4) cancel = true;
  };
  EXPECT_THROW(typical_distances(rig, metric, metric_feature_options(metric, {}), control),
               Cancelled);
  EXPECT_EQ(seen.size(), 3u) << "stopped before the fourth target";
}

}  // namespace
}  // namespace blendmetric
