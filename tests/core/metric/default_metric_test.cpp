// The shipped default metric (learned from the AI-observer panel on ICT-FaceKit) and
// how it is applied to another face.
#include <gtest/gtest.h>

#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/experiment/response_triplets.h"
#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/rig_fingerprint.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

TEST(DefaultMetric, LoadsAndNamesItsProvenance) {
  const LearnedMetric m = default_metric();
  EXPECT_EQ(m.num_features(), kNumFeatures);
  EXPECT_EQ(m.feature_names, feature_names());
  EXPECT_NE(m.observers.find("AI vision-model observer panel"), std::string::npos);
  EXPECT_NE(m.observers.find("not people"), std::string::npos);
  EXPECT_NE(m.face.find("ICT-FaceKit"), std::string::npos);
  EXPECT_FALSE(m.protocol.empty());
  EXPECT_FALSE(m.created.empty());
  EXPECT_EQ(metric_provenance(m), "learned from an AI-observer panel");
  bool has_cv = false, has_euclid = false;
  for (const auto& [name, v] : m.accuracy) {
    has_cv = has_cv || name == "perceptual_cv";
    has_euclid = has_euclid || name == "euclidean_cv";
    EXPECT_GT(v, 0.5) << name;
    EXPECT_LE(v, 1.0) << name;
  }
  EXPECT_TRUE(has_cv && has_euclid);
}

TEST(DefaultMetric, RefitRangesOnTheSampleFaceSeparateWeakFromFullExpressions) {
  // Another face: the ranges are refit on the sample face's calibration set. Then, for
  // every target, a weak expression (w = 0.25) is nearer the neutral than the full one
  // (w = 1), and a face is at distance 0 from itself. (The metric is not monotone over
  // the whole range on this face: `happy` peaks near w = 0.75, through its normal_y
  // kurtosis weight; the README says so.)
  const Rig rig = make_sample_face();
  bool refit = false;
  const LearnedMetric m = adapt_metric(default_metric(), rig, FeatureOptions{}, &refit);
  EXPECT_TRUE(refit);
  FeatureExtractor fx(rig);
  const Eigen::VectorXd f0 = fx.compute(Eigen::VectorXd::Zero(5));
  EXPECT_EQ(m.distance(f0, f0), 0.0);
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd weak = Eigen::VectorXd::Zero(5), full = Eigen::VectorXd::Zero(5);
    weak[k] = 0.25;
    full[k] = 1.0;
    EXPECT_LT(m.distance(f0, fx.compute(weak)), m.distance(f0, fx.compute(full))) << rig.target_names[k];
  }
  // The calibration features land inside [0, 1] under the refit ranges (those of the
  // attributes the metric weighs: the others keep their stored ranges, not computed).
  Eigen::VectorXd full = Eigen::VectorXd::Zero(5);
  full[1] = 1.0;
  Eigen::VectorXd x = fx.compute(full);
  const LearnedMetric stored = default_metric();
  const AttributeMask used = attributes_used(stored.weights);
  for (int j = 0; j < kNumFeatures; ++j) {
    const double span = m.ranges.max[j] - m.ranges.min[j];
    if (!used[static_cast<size_t>(j / kNumStatistics)]) {
      EXPECT_EQ(m.ranges.min[j], stored.ranges.min[j]);
      EXPECT_EQ(m.ranges.max[j], stored.ranges.max[j]);
    } else if (span > 0) {
      EXPECT_GE((x[j] - m.ranges.min[j]) / span, -1e-9) << feature_names()[j];
      EXPECT_LE((x[j] - m.ranges.max[j]) / span, 1e-9) << feature_names()[j];
    }
  }
}

// The AI-observer panel, when ../shared holds it and ICT-FaceKit.
struct Panel {
  Rig rig;
  ExpressionSet expressions;
  std::vector<Response> responses;
  std::filesystem::path dir;
};

bool load_panel(Panel& p) {
  const auto ict = testing::ict_facekit_path();
  p.dir = std::filesystem::path(BLENDMETRIC_SOURCE_DIR) / ".." / "shared" / "panels" / "ict-train-v1";
  if (ict.empty() || !std::filesystem::exists(p.dir / "responses.csv")) return false;
  p.rig = load_rig(ict);
  p.expressions = read_expression_set(p.dir / "expressions.csv", p.rig, {"emo_*"});
  p.responses = read_responses(p.dir / "responses.csv");
  return true;
}

TEST(AiObserverPanel, MajorityLabelsMatchAnIndependentCount) {
  Panel p;
  if (!load_panel(p)) GTEST_SKIP() << "ICT-FaceKit or the ict-train-v1 panel not found in ../shared";
  const ResponseTriplets rt = triplets_from_responses(p.responses);
  ASSERT_EQ(rt.triplets.size(), 600u);
  const AggregationResult agg =
      aggregate_responses(p.responses, rt.expressions, rt.triplets, rt.triplet_ids, {}, AggregationOptions{});
  ASSERT_EQ(agg.labels.size(), 600u);  // 3 judgments each: never a tie
  // Count from the raw rows: for each triplet id, how often the chosen face is the
  // first-shown A of that triplet.
  std::map<std::string, std::pair<std::string, int>> first_a;  // id -> (A id, votes for it)
  std::map<std::string, int> total;
  for (const Response& r : p.responses) {
    first_a.emplace(r.triplet, std::make_pair(r.a, 0));
    const std::string chosen = r.choice == 'a' ? r.a : r.c;
    if (chosen == first_a[r.triplet].first) ++first_a[r.triplet].second;
    ++total[r.triplet];
  }
  for (size_t i = 0; i < agg.labels.size(); ++i) {
    const std::string& id = rt.triplet_ids[static_cast<size_t>(agg.label_triplet[i])];
    EXPECT_EQ(total[id], 3) << id;
    EXPECT_EQ(rt.expressions.ids[agg.labels[i].a], first_a[id].first);
    EXPECT_EQ(agg.labels[i].r, first_a[id].second >= 2 ? 1 : 0) << id;
    EXPECT_EQ(agg.labels[i].votes_a, first_a[id].second) << id;
  }
}

TEST(AiObserverPanel, LearningOnSeventyPercentBeatsUniformWeightsOnTheRest) {
  Panel p;
  if (!load_panel(p)) GTEST_SKIP() << "ICT-FaceKit or the ict-train-v1 panel not found in ../shared";
  std::vector<std::string> ids;
  const auto triplets = read_triplets(p.dir / "triplets.csv", p.expressions, &ids);
  const AggregationResult agg = aggregate_responses(p.responses, p.expressions, triplets, ids, {}, {});
  FeatureExtractor fx(p.rig);
  Eigen::MatrixXd f(p.expressions.size(), kNumFeatures);
  for (int i = 0; i < p.expressions.size(); ++i) f.row(i) = fx.compute(p.expressions.weights.row(i).transpose()).transpose();
  const Eigen::MatrixXd fn = normalized_features(f);
  const Split split = random_split(static_cast<int>(agg.labels.size()), 0.7, 1);
  std::vector<LabeledTriplet> train;
  for (int i : split.train) train.push_back(agg.labels[static_cast<size_t>(i)]);
  const LearnedMetric m = learn_metric(fn, train, MetricLearningOptions{});
  const double learned = prediction_accuracy(weighted_feature_distance_matrix(fn, m.weights), agg.labels, split.test);
  const double uniform =
      prediction_accuracy(weighted_feature_distance_matrix(fn, Eigen::VectorXd::Ones(kNumFeatures)), agg.labels, split.test);
  EXPECT_GT(learned, uniform);
}

TEST(AiObserverPanel, ShippedMetricReproducesItsRecordedCrossValidatedAccuracy) {
  Panel p;
  if (!load_panel(p)) GTEST_SKIP() << "ICT-FaceKit or the ict-train-v1 panel not found in ../shared";
  const LearnedMetric shipped = default_metric();
  EXPECT_EQ(shipped.rig_fingerprint, rig_fingerprint(p.rig));
  const ResponseTriplets rt = triplets_from_responses(p.responses);
  std::vector<Triplet> triplets;
  for (const Triplet& q : rt.triplets) {
    triplets.push_back({p.expressions.index_of(rt.expressions.ids[q.ref]), p.expressions.index_of(rt.expressions.ids[q.a]),
                        p.expressions.index_of(rt.expressions.ids[q.c])});
  }
  const AggregationResult agg = aggregate_responses(p.responses, p.expressions, triplets, rt.triplet_ids, {}, {});
  FeatureExtractor fx(p.rig);
  Eigen::MatrixXd f(p.expressions.size(), kNumFeatures);
  for (int i = 0; i < p.expressions.size(); ++i) f.row(i) = fx.compute(p.expressions.weights.row(i).transpose()).transpose();
  MetricLearningOptions lo;
  lo.lambda = shipped.lambda;
  lo.seed = static_cast<unsigned>(shipped.training.seed);
  const Eigen::MatrixXd D = euclidean_distance_matrix(p.rig, p.expressions.weights);
  double euclid = 0;
  const double cv = cross_validated_accuracy(normalized_features(f), agg.labels, 5, shipped.training.seed, lo, &D, &euclid);
  double recorded_cv = -1, recorded_euclid = -1;
  for (const auto& [name, v] : shipped.accuracy) {
    if (name == "perceptual_cv") recorded_cv = v;
    if (name == "euclidean_cv") recorded_euclid = v;
  }
  EXPECT_NEAR(cv, recorded_cv, 1e-9);
  EXPECT_NEAR(euclid, recorded_euclid, 1e-12);
  // And learning on all labels gives the shipped weights back.
  const LearnedMetric again = learn_metric(normalized_features(f), agg.labels, lo);
  EXPECT_LT((again.weights - shipped.weights).cwiseAbs().maxCoeff(), 1e-6 * (1 + shipped.weights.maxCoeff()));
}

}  // namespace
}  // namespace blendmetric
