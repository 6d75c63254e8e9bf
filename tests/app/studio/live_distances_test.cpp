// LiveDistances with the perceptual distance on its worker: update() returns at once
// with the readout marked pending, and once the worker is idle the readout equals the
// distance computed on the calling thread.
#include "blendmetric/studio/live_distances.h"

#include <gtest/gtest.h>

#include <cmath>

#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/sample_face.h"

namespace blendmetric::studio {
namespace {

TEST(LiveDistances, PerceptualOnTheWorkerEqualsTheCallersOnceIdle) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = adapt_metric(default_metric(), rig, FeatureOptions{});
  LiveDistances worker(rig, metric, FeatureOptions{}, PerceptualThread::kWorker);
  LiveDistances caller(rig, metric, FeatureOptions{}, PerceptualThread::kCaller);
  EXPECT_TRUE(worker.perceptual_on_worker());
  EXPECT_FALSE(caller.perceptual_on_worker());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  // A drag: many updates in a row, each replacing the last unfinished request.
  for (int i = 1; i <= 10; ++i) {
    w[0] = 0.05 * i;
    const DistanceReadout r = worker.update(w, false);
    EXPECT_TRUE(r.perceptual_pending);
    EXPECT_GT(r.euclidean, 0.0);  // the cheap distances are of these weights at once
  }
  worker.wait_idle();
  const DistanceReadout done = worker.readout();
  const DistanceReadout expected = caller.update(w, false);
  EXPECT_FALSE(done.perceptual_pending);
  EXPECT_FALSE(expected.perceptual_pending);
  EXPECT_GT(expected.perceptual, 0.0);
  EXPECT_DOUBLE_EQ(done.perceptual, expected.perceptual);
  EXPECT_DOUBLE_EQ(done.euclidean, expected.euclidean);
  EXPECT_DOUBLE_EQ(done.parametric, expected.parametric);
  // Sensitivities asked for after the drag are computed too.
  worker.request_sensitivities(w);
  worker.wait_idle();
  EXPECT_FALSE(worker.busy());
  for (double s : worker.sensitivities()) EXPECT_TRUE(std::isfinite(s));
}

TEST(LiveDistances, AutomaticallyOnTheWorkerOnlyForLargeRigs) {
  const Rig rig = make_sample_face();  // 3,807 vertices
  LiveDistances live(rig, adapt_metric(default_metric(), rig, FeatureOptions{}));
  EXPECT_FALSE(live.perceptual_on_worker());
  EXPECT_LT(rig.num_vertices(), kPerceptualOnWorkerVertices);
}

}  // namespace
}  // namespace blendmetric::studio
