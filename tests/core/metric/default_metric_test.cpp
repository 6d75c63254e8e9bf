// The shipped default metric (learned from the AI-observer panel on ICT-FaceKit) and
// how it is applied to another face.
#include <gtest/gtest.h>

#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/experiment/response_triplets.h"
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
  EXPECT_EQ(m.num_features(), kNumAllFeatures);
  EXPECT_EQ(m.feature_names, all_feature_names());
  EXPECT_EQ(m.ranges.scaling, FeatureScaling::kRigSpan);
  EXPECT_NE(m.observers.find("AI vision-model observer panel"), std::string::npos);
  EXPECT_NE(m.observers.find("ict-arkit-train-v1"), std::string::npos);
  EXPECT_NE(m.observers.find("not people"), std::string::npos);
  EXPECT_NE(m.face.find("ICT-FaceKit"), std::string::npos);
  EXPECT_FALSE(m.protocol.empty());
  EXPECT_FALSE(m.created.empty());
  EXPECT_EQ(metric_provenance(m), "learned from an AI-observer panel");
  // Held-out-expression accuracies per panel, beside Euclidean's.
  int recorded = 0;
  for (const auto& [name, v] : m.accuracy) {
    if (name.rfind("heldout_expressions_", 0) == 0 ||
        name.rfind("euclidean_heldout_expressions_", 0) == 0)
      ++recorded;
    EXPECT_GT(v, 0.5) << name;
    EXPECT_LE(v, 1.0) << name;
  }
  EXPECT_EQ(recorded, 4);
  // Left and right halves of a region are learned as one weight.
  const auto& n = m.feature_names;
  for (size_t j = 0; j < n.size(); ++j) {
    const size_t at = n[j].find(".minus_x.");
    if (at == std::string::npos) continue;
    const std::string twin = n[j].substr(0, at) + ".plus_x." + n[j].substr(at + 9);
    const auto k = static_cast<size_t>(std::find(n.begin(), n.end(), twin) - n.begin());
    ASSERT_LT(k, n.size());
    EXPECT_EQ(m.weights[static_cast<Eigen::Index>(j)], m.weights[static_cast<Eigen::Index>(k)])
        << n[j];
  }
}

TEST(DefaultMetric, OnTheSampleFaceItIsRescaledByTheFacesOwnSpan) {
  const Rig rig = make_sample_face();
  bool refit = false;
  const LearnedMetric m = adapt_metric(default_metric(), rig, FeatureOptions{}, &refit);
  EXPECT_TRUE(refit);
  FeatureExtractor fx(rig, metric_feature_options(m, {}));
  const Eigen::VectorXd f0 = fx.compute(Eigen::VectorXd::Zero(5));
  EXPECT_EQ(m.distance(f0, f0), 0.0);
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd weak = Eigen::VectorXd::Zero(5), full = Eigen::VectorXd::Zero(5);
    weak[k] = 0.25;
    full[k] = 1.0;
    EXPECT_LT(m.distance(f0, fx.compute(weak)), m.distance(f0, fx.compute(full)))
        << rig.target_names[k];
  }
}

// The default weighs the paper's pooled statistics on ICT-FaceKit's mesh, any person of it,
// and applies its metric for other meshes (the region features alone) elsewhere.
TEST(DefaultMetric, WeighsThePooledStatisticsOnlyOnTheMeshItWasLearnedOn) {
  const LearnedMetric stored = default_metric();
  ASSERT_NE(stored.other_meshes, nullptr);
  EXPECT_GT(stored.weights.head(kNumFeatures).maxCoeff(), 0);
  EXPECT_EQ(stored.other_meshes->weights.head(kNumFeatures).maxCoeff(), 0);
  EXPECT_EQ(metric_provenance(*stored.other_meshes), "learned from an AI-observer panel");

  const Rig sample = make_sample_face();
  bool refit = false, other_mesh = false;
  const LearnedMetric on_sample = adapt_metric(stored, sample, {}, &refit, &other_mesh);
  EXPECT_TRUE(other_mesh);
  EXPECT_TRUE(refit);
  EXPECT_EQ(on_sample.weights, stored.other_meshes->weights);
  EXPECT_EQ(adapted_metric_name(on_sample, refit, other_mesh),
            "learned from an AI-observer panel; its metric for other meshes; feature ranges "
            "refit on this rig");

  const auto ict = testing::ict_facekit_path();
  if (ict.empty()) GTEST_SKIP() << "ICT-FaceKit is not in ../shared";
  const Rig generic = load_rig(ict);
  EXPECT_EQ(mesh_fingerprint(generic), stored.mesh_fingerprint);
  const LearnedMetric on_ict = adapt_metric(stored, generic, {}, &refit, &other_mesh);
  EXPECT_FALSE(other_mesh);
  EXPECT_FALSE(refit);  // the rig it was learned on: nothing changes
  EXPECT_EQ(on_ict.weights, stored.weights);
  // Another person: the same mesh, another shape, so the same weights, rescaled by its span.
  RigLoadOptions person;
  person.identity = {0.5, -0.5};
  const Rig other = load_rig(ict, person);
  EXPECT_NE(rig_fingerprint(other), rig_fingerprint(generic));
  EXPECT_EQ(mesh_fingerprint(other), mesh_fingerprint(generic));
  const LearnedMetric on_person = adapt_metric(stored, other, {}, &refit, &other_mesh);
  EXPECT_FALSE(other_mesh);
  EXPECT_TRUE(refit);
  EXPECT_EQ(on_person.weights, stored.weights);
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
  p.dir =
      std::filesystem::path(BLENDMETRIC_SOURCE_DIR) / ".." / "shared" / "panels" / "ict-train-v1";
  if (ict.empty() || !std::filesystem::exists(p.dir / "responses.csv")) return false;
  p.rig = load_rig(ict);
  p.expressions = read_expression_set(p.dir / "expressions.csv", p.rig);
  p.responses = read_responses(p.dir / "responses.csv");
  return true;
}

TEST(AiObserverPanel, MajorityLabelsMatchAnIndependentCount) {
  Panel p;
  if (!load_panel(p))
    GTEST_SKIP() << "ICT-FaceKit or the ict-train-v1 panel not found in ../shared";
  const ResponseTriplets rt = triplets_from_responses(p.responses);
  ASSERT_EQ(rt.triplets.size(), 600u);
  const AggregationResult agg = aggregate_responses(p.responses, rt.expressions, rt.triplets,
                                                    rt.triplet_ids, {}, AggregationOptions{});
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
  if (!load_panel(p))
    GTEST_SKIP() << "ICT-FaceKit or the ict-train-v1 panel not found in ../shared";
  std::vector<std::string> ids;
  const auto triplets = read_triplets(p.dir / "triplets.csv", p.expressions, &ids);
  const AggregationResult agg =
      aggregate_responses(p.responses, p.expressions, triplets, ids, {}, {});
  FeatureExtractor fx(p.rig);
  Eigen::MatrixXd f(p.expressions.size(), kNumFeatures);
  for (int i = 0; i < p.expressions.size(); ++i)
    f.row(i) = fx.compute(p.expressions.weights.row(i).transpose()).transpose();
  const Eigen::MatrixXd fn = normalized_features(f);
  const Split split = random_split(static_cast<int>(agg.labels.size()), 0.7, 1);
  std::vector<LabeledTriplet> train;
  for (int i : split.train) train.push_back(agg.labels[static_cast<size_t>(i)]);
  const LearnedMetric m = learn_metric(fn, train, MetricLearningOptions{});
  const double learned =
      prediction_accuracy(weighted_feature_distance_matrix(fn, m.weights), agg.labels, split.test);
  const double uniform =
      prediction_accuracy(weighted_feature_distance_matrix(fn, Eigen::VectorXd::Ones(kNumFeatures)),
                          agg.labels, split.test);
  EXPECT_GT(learned, uniform);
}

}  // namespace
}  // namespace blendmetric
