// The evaluation protocol's splits and per-source tables, against configurations whose
// answers are known: expression splits share no expression between training and test,
// and a distance that agrees with every label of one source and none of another scores
// 100% and 0% there.
#include "blendmetric/evaluation/metric_evaluation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include <random>
#include <set>

#include "blendmetric/features/region_features.h"
#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

// M expressions on a line (feature = position), every triplet labelled by the nearer
// one; the labels of source 1 reversed.
StudyData line_study(int m) {
  StudyData d;
  d.features.resize(m, 1);
  d.params.resize(m, 1);
  d.euclidean.resize(m, m);
  for (int i = 0; i < m; ++i) {
    d.ids.push_back("e" + std::to_string(i));
    d.features(i, 0) = d.params(i, 0) = i;
    for (int j = 0; j < m; ++j) d.euclidean(i, j) = std::abs(i - j);
  }
  d.feature_names = {"disp_x.mean"};
  d.param_names = {"w"};
  d.sources = {"agrees", "reversed"};
  std::mt19937 rng(3);
  for (int t = 0; t < 2000; ++t) {
    const int r = static_cast<int>(rng() % m), a = static_cast<int>(rng() % m),
              c = static_cast<int>(rng() % m);
    if (r == a || r == c || a == c || std::abs(r - a) == std::abs(r - c)) continue;
    const int source = t % 2;
    const int nearer_a = std::abs(r - a) < std::abs(r - c) ? 1 : 0;
    d.labels.push_back({r, a, c, source == 0 ? nearer_a : 1 - nearer_a, 1, 0});
    d.label_source.push_back(source);
  }
  return d;
}

TEST(MetricEvaluation, ExpressionSplitsShareNoExpressionBetweenTrainingAndTest) {
  const StudyData d = line_study(20);
  EvaluationOptions o;
  o.unit = SplitUnit::kExpressions;
  for (int rep = 0; rep < 10; ++rep) {
    std::vector<int> train_expressions;
    const Split s = evaluation_split(d, o, rep, &train_expressions);
    ASSERT_FALSE(s.test.empty());
    const std::set<int> trained(train_expressions.begin(), train_expressions.end());
    std::set<int> seen;
    for (int i : s.train) {
      for (int e : {d.labels[i].ref, d.labels[i].a, d.labels[i].c}) {
        EXPECT_TRUE(trained.count(e));
        seen.insert(e);
      }
    }
    for (int i : s.test) {
      for (int e : {d.labels[i].ref, d.labels[i].a, d.labels[i].c}) {
        EXPECT_FALSE(trained.count(e)) << "test triplet " << i << " uses training expression " << e;
      }
    }
  }
}

TEST(MetricEvaluation, TripletSplitsAreTheSeventyThirtyOfTheLabels) {
  const StudyData d = line_study(20);
  const Split s = evaluation_split(d, EvaluationOptions{}, 0);
  EXPECT_EQ(s.train.size() + s.test.size(), d.labels.size());
  EXPECT_NEAR(static_cast<double>(s.train.size()) / static_cast<double>(d.labels.size()), 0.7,
              0.01);
}

TEST(MetricEvaluation, PerSourceTablesScoreEachSourceOnItsOwnLabels) {
  const StudyData d = line_study(20);
  EvaluationOptions o;
  o.unit = SplitUnit::kExpressions;
  o.repeats = 5;
  const EvaluationResult r = evaluate_metrics(d, o);
  ASSERT_EQ(r.by_source.size(), 2u);
  EXPECT_EQ(r.by_source[0].first, "agrees");
  EXPECT_EQ(r.by_source[0].second[0].name, "Euclidean");
  EXPECT_DOUBLE_EQ(r.by_source[0].second[0].test.mean, 1.0);
  EXPECT_DOUBLE_EQ(r.by_source[1].second[0].test.mean, 0.0);
  EXPECT_EQ(r.unit, SplitUnit::kExpressions);
}

// The solver contract: progress as one (stage, fraction) callback; cancelled, the splits
// done so far stand and the result says so.
TEST(MetricEvaluation, ProgressRisesToOneAndACancelKeepsTheFinishedSplits) {
  const StudyData d = line_study(20);
  EvaluationOptions o;
  o.repeats = 4;
  std::vector<double> seen;
  RunControl control;
  control.progress = [&](const std::string& stage, double f) {
    EXPECT_EQ(stage, "evaluate");
    seen.push_back(f);
  };
  const EvaluationResult all = evaluate_metrics(d, o, control);
  EXPECT_EQ(all.termination, Termination::kCompleted);
  EXPECT_EQ(all.repeats, 4);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  EXPECT_EQ(all.brief_report().rfind("Table 1 over 4 splits of the triplets", 0), 0u)
      << all.brief_report();

  std::atomic<bool> cancel{false};
  control.cancel = &cancel;
  control.progress = [&](const std::string&, double f) {
    if (f >= 0.5) cancel = true;  // halfway: the split in progress finishes, no more
  };
  const EvaluationResult part = evaluate_metrics(d, o, control);
  EXPECT_EQ(part.termination, Termination::kCancelled);
  EXPECT_EQ(part.repeats, 2);
  EXPECT_EQ(part.table1[0].test_accuracy.size(), 2u);
  EXPECT_NE(part.brief_report().find("cancelled after 2 of 4 splits"), std::string::npos)
      << part.brief_report();
}

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

// What a learned metric may weigh: --features picks paper or region columns, --without
// drops the five statistics of whole attributes; the other columns stay as they are.
TEST(MetricEvaluation, UnweighedColumnsAreZeroAndTheOthersUntouched) {
  const AttributeMask none = parse_attribute_list("", "--without");
  EXPECT_EQ(std::count(none.begin(), none.end(), true), 0);
  const AttributeMask drop = parse_attribute_list("saliency,k_gauss", "--without");
  for (int a = 0; a < kNumAttributes; ++a)
    EXPECT_EQ(drop[static_cast<size_t>(a)], a == kSaliency || a == kKGauss) << a;
  for (const char* bad : {"salience", "saliency,", "k_gauss.median", ",disp_x"}) {
    try {
      parse_attribute_list(bad, "--without");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--without: '"), std::string::npos) << e.what();
    }
  }
  const std::vector<std::string>& names = all_feature_names();
  const auto cols = static_cast<Eigen::Index>(names.size());
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(3, cols);
  Eigen::MatrixXd f = ones;
  zero_unweighed_columns(f, names, LearnedFeatures::kAll, drop);
  for (Eigen::Index j = 0; j < cols; ++j) {
    const std::string& n = names[static_cast<size_t>(j)];
    const bool dropped = n.rfind("saliency.", 0) == 0 || n.rfind("k_gauss.", 0) == 0;
    EXPECT_EQ(f.col(j).sum(), dropped ? 0.0 : 3.0) << n;
  }
  f = ones;
  zero_unweighed_columns(f, names, LearnedFeatures::kRegions, {});
  EXPECT_EQ(f.leftCols(kNumFeatures).sum(), 0.0);
  EXPECT_EQ(f.rightCols(cols - kNumFeatures).sum(), 3.0 * static_cast<double>(cols - kNumFeatures));
  f = ones;
  zero_unweighed_columns(f, names, LearnedFeatures::kPaper, drop);
  EXPECT_EQ(f.leftCols(kNumFeatures).sum(), 3.0 * (kNumFeatures - 2 * kNumStatistics));
  EXPECT_EQ(f.rightCols(cols - kNumFeatures).sum(), 0.0);
}

}  // namespace
}  // namespace blendmetric
