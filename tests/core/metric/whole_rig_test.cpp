// What a user may take for granted of the default metric over the whole rig, not only
// over the expressions it was learned on: every target alone at weight 1 visible and
// none exploding, left and right twins alike, distances rising with the weight,
// continuity, and an exact reproduction at distance 0. The default metric on ICT-FaceKit
// (skipped when absent) and on the sample face, a rig it was not learned on; and the
// metric the experiment learns on the sample face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "blendmetric/evaluation/experiment_pipeline.h"
#include "blendmetric/experiment/expression_grid.h"
#include "blendmetric/experiment/triplets.h"
#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

struct Measured {
  std::map<std::string, double> full, half, quarter;
};

class WholeRig {
 public:
  WholeRig(const Rig& rig, const LearnedMetric& metric)
      : rig_(rig),
        metric_(adapt_metric(metric, rig, {})),
        fx_(rig, metric_feature_options(metric_, {})) {}
  double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return metric_.distance(fx_.compute(a), fx_.compute(b));
  }
  // From the blend of `w` to the same face given as a mesh (a reference reproduced exactly).
  double distance_to_mesh(const Eigen::VectorXd& w) {
    const Eigen::VectorXd f = fx_.compute(w);
    return metric_.distance(f, fx_.compute_positions(blend(rig_, w)));
  }
  Measured singles() {
    Measured m;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(rig_.num_targets());
    for (int k = 0; k < rig_.num_targets(); ++k) {
      Eigen::VectorXd w = zero;
      const std::string& name = rig_.target_names[static_cast<size_t>(k)];
      w[k] = 1;
      m.full[name] = distance(zero, w);
      w[k] = 0.5;
      m.half[name] = distance(zero, w);
      w[k] = 0.25;
      m.quarter[name] = distance(zero, w);
    }
    return m;
  }

 private:
  const Rig& rig_;
  LearnedMetric metric_;
  FeatureExtractor fx_;
};

double median(std::map<std::string, double> m) {
  std::vector<double> v;
  for (const auto& [k, x] : m) v.push_back(x);
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void check_whole_rig(const Rig& rig, const LearnedMetric& metric) {
  WholeRig w(rig, metric);
  const Measured m = w.singles();
  const double med = median(m.full);
  ASSERT_GT(med, 0);
  int rising = 0;
  for (const auto& [name, d] : m.full) {
    EXPECT_GE(d, 0.05 * med) << name << " is nearly blind";
    EXPECT_LE(d, 30 * med) << name << " explodes";
    if (m.quarter.at(name) < m.half.at(name) && m.half.at(name) < d) ++rising;
    for (const auto& [l, r] : {std::pair{"_L", "_R"}, std::pair{"Left", "Right"}}) {
      const std::string ls(l);
      if (name.size() > ls.size() && name.compare(name.size() - ls.size(), ls.size(), ls) == 0) {
        const std::string twin = name.substr(0, name.size() - ls.size()) + r;
        if (!m.full.count(twin)) continue;
        EXPECT_LE(std::abs(d - m.full.at(twin)), 0.25 * std::max(d, m.full.at(twin)))
            << name << " vs " << twin;
      }
    }
  }
  EXPECT_GE(rising, static_cast<int>(std::ceil(0.95 * static_cast<double>(m.full.size()))));
  // Continuity at a mix of a few targets, and a face at distance 0 from itself.
  const int n = rig.num_targets();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; k += std::max(1, n / 4)) x[k] = 0.3 / std::max(1, std::min(n, 4));
  const double from_neutral = w.distance(Eigen::VectorXd::Zero(n), x);
  ASSERT_GT(from_neutral, 0);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd y = x;
    y[k] += 1e-6;
    EXPECT_LE(w.distance(x, y), 1e-3 * from_neutral) << rig.target_names[static_cast<size_t>(k)];
  }
  EXPECT_LE(w.distance_to_mesh(x), 1e-9 * from_neutral);
}

TEST(WholeRig, DefaultMetricOnIctFaceKit) {
  const auto ict = testing::ict_facekit_path();
  if (ict.empty()) GTEST_SKIP() << "ICT-FaceKit is not in ../shared";
  check_whole_rig(load_rig(ict), default_metric());
}

TEST(WholeRig, DefaultMetricOnTheSampleFace) {
  check_whole_rig(make_sample_face(), default_metric());
}

// On a rig it was not learned on, the default metric may not lose more than a few points
// to the Euclidean distance on any panel. Where the two order a triplet alike they score
// alike, so their disagreement over the triplets of the paper's protocol on the sample
// face (grid 0.1, 28 selected, all triplets past the 0.001 threshold) bounds the loss.
// Measured 2.65% on 2026-12-24 with ict-panels-v3, the metric ict-panels-v4 applies on
// other meshes (README): the 3 points hold.
TEST(WholeRig, OnTheSampleFaceTheDefaultMetricOrdersThePapersTripletsAsEuclideanDoes) {
  const Rig rig = make_sample_face();
  const ExpressionSet set = select_uniform_by_distance(rig, expression_grid(rig, 0.1), 28);
  const std::vector<Triplet> triplets = all_triplets(rig, set, 0.001);
  ASSERT_GT(triplets.size(), 1000u);
  const Eigen::MatrixXd p = distance_matrix(rig, set.weights, "default", {});
  const Eigen::MatrixXd e = euclidean_distance_matrix(rig, set.weights);
  int differ = 0;
  for (const Triplet& t : triplets)
    differ += (p(t.ref, t.a) < p(t.ref, t.c)) != (e(t.ref, t.a) < e(t.ref, t.c));
  const double share = static_cast<double>(differ) / static_cast<double>(triplets.size());
  std::printf(
      "default metric vs Euclidean on the sample face: %d of %zu triplets differ (%.2f%%)\n",
      differ, triplets.size(), 100 * share);
  EXPECT_LE(share, 0.03);
}

// A metric `experiment` learns on the sample face by default (SIMULATED observers; the
// paper's and the region features, rig span), over the sample face's whole rig.
TEST(WholeRig, AMetricTheExperimentLearnsOnTheSampleFace) {
  const Rig rig = make_sample_face();
  ExperimentOptions o;
  o.learned =
      LearnedFeatures::kAll;  // the learner chooses among the paper's and the region features
  o.evaluation.repeats = 2;
  o.expression_repeats = 2;
  o.evaluation.lambdas = {0.1, 1};
  testing::TempDir dir;
  run_experiment(rig, o, dir / "report");
  const LearnedMetric m = load_metric(dir / "report" / "metric.json");
  ASSERT_EQ(m.ranges.scaling, FeatureScaling::kRigSpan);
  ASSERT_GT(m.weights.tail(kNumRegionFeatures).maxCoeff(), 0);
  check_whole_rig(rig, m);
}

}  // namespace
}  // namespace blendmetric
