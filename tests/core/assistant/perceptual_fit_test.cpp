// The perceptual fit (Eq. 8) on references made by rigs with known weights.
#include "blendmetric/assistant/perceptual_fit.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <numeric>

#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/sample_face.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

// Metrics with W = 1 on chosen features, ranges refit on the rig.
LearnedMetric metric_on(const Rig& rig, const std::vector<int>& features) {
  LearnedMetric m;
  m.feature_names = feature_names();
  m.weights = Eigen::VectorXd::Zero(kNumFeatures);
  for (int j : features) m.weights[j] = 1;
  m.ranges = {feature_names(), Eigen::VectorXd::Zero(kNumFeatures),
              Eigen::VectorXd::Ones(kNumFeatures)};
  return adapt_metric(m, rig, FeatureOptions{});
}
std::vector<int> first_features(int count) {
  std::vector<int> j(static_cast<size_t>(count));
  std::iota(j.begin(), j.end(), 0);
  return j;
}
// Displacement and normal features: exact Jacobian, and the targets are told apart.
LearnedMetric shape_metric(const Rig& rig) {
  return metric_on(rig, first_features(6 * kNumStatistics));
}

// Constraint satisfied exactly: no tolerance.
void expect_feasible(const Rig& rig, const Eigen::VectorXd& w) {
  ASSERT_EQ(w.size(), rig.num_targets());
  EXPECT_GE(w.minCoeff(), 0.0);
  EXPECT_LE(w.maxCoeff(), 1.0);
  if (rig.constraint == WeightConstraint::kSimplex) {
    EXPECT_LE(w.sum(), 1.0);
  }
}

Eigen::VectorXd sample_weights() {
  Eigen::VectorXd w(5);
  w << 0.3, 0.1, 0, 0.25, 0.05;
  return w;
}

TEST(PerceptualFit, ReachesTheTrueWeightsDistanceAndRecoversThemWhereTheMetricTellsThemApart) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = shape_metric(rig);
  const Eigen::VectorXd truth = sample_weights();
  const FitReference ref = reference_from_positions(rig, blend(rig, truth), {}, "truth");
  PerceptualObjective objective(rig, ref.features, metric, {}, 0.0);
  const double d_true = objective.distance(truth);
  EXPECT_LT(d_true, 1e-9);  // same rig, same features

  // Precondition measured here: the weighted Jacobian at the truth has full column rank,
  // so the metric can tell the targets apart near it.
  FeatureExtractor fx(rig);
  fx.compute(truth);
  FeatureJacobian jac(fx);
  const Eigen::MatrixXd J = jac.compute(truth, attributes_used(metric.weights));
  Eigen::VectorXd s(kNumFeatures);
  for (int j = 0; j < kNumFeatures; ++j) {
    const double r = metric.ranges.max[j] - metric.ranges.min[j];
    s[j] = r > 0 ? std::sqrt(metric.weights[j]) / r : 0.0;
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(s.asDiagonal() * J).singularValues();
  ASSERT_GT(sv.minCoeff(), 1e-3 * sv.maxCoeff());

  // From the neutral and the other generic starts only (no geometric start).
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {});
  expect_feasible(rig, fit.weights);
  EXPECT_LE(fit.distance, d_true + 1e-3);
  EXPECT_LT((fit.weights - truth).cwiseAbs().maxCoeff(), 0.01) << fit.weights.transpose();
  EXPECT_LE(fit.objective, fit.best_start_objective);
  EXPECT_GT(fit.distance_before, fit.distance);
  EXPECT_GT(fit.iterations, 0);
  EXPECT_GE(fit.vertex_rms, 0.0);
}

TEST(PerceptualFit, DefaultMetricFitIsNeverWorseThanItsStartsAndStaysFeasibleOnABoxRig) {
  Rig rig = make_sample_face();
  rig.constraint = WeightConstraint::kBox;
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  Eigen::VectorXd truth(5);
  truth << 0.8, 0.0, 0.6, 1.0, 0.2;  // sum 2.6: only the box allows it
  const FitReference ref = reference_from_positions(rig, blend(rig, truth), metric_feature_options(metric, {}), "truth");
  PerceptualFitOptions opt;
  opt.geometric_start = fit_geometric(rig, ref.positions).weights;
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {}, opt);
  expect_feasible(rig, fit.weights);
  PerceptualObjective objective(rig, ref.features, metric, {}, 0.0);
  EXPECT_LE(fit.distance, objective.distance(truth) + 1e-3);
  for (const FitStart& s : fit.starts) EXPECT_LE(fit.objective, s.objective) << s.name;
  EXPECT_EQ(fit.starts[0].name, "geometric");
  EXPECT_TRUE(fit.starts[0].optimized);
}

TEST(PerceptualFit, L1KeepsTheNumberOfNonzeroWeightsFromGrowing) {
  const Rig rig = make_sample_face();
  // Without the displacement skewness and kurtosis: they are scale-invariant, so they
  // jump between w = 0 (no displacement: defined as 0) and any w > 0, and such a metric
  // prefers a weight of 1e-11 to an exact 0.
  std::vector<int> features;
  for (int j = 0; j < 6 * kNumStatistics; ++j) {
    const int s = j % kNumStatistics;
    if (j >= 3 * kNumStatistics || (s != 2 && s != 3)) features.push_back(j);
  }
  const LearnedMetric metric = metric_on(rig, features);
  Eigen::VectorXd truth(5);
  truth << 0.2, 0.15, 0.1, 0.25, 0.1;
  const FitReference ref = reference_from_positions(rig, blend(rig, truth), {}, "truth");
  int previous = rig.num_targets() + 1;
  std::vector<int> counts;
  for (const double alpha : {0.0, 0.05, 0.2, 0.5, 1.0, 3.0}) {
    PerceptualFitOptions opt;
    opt.alpha = alpha;
    const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {}, opt);
    expect_feasible(rig, fit.weights);
    EXPECT_EQ(fit.nonzero, (fit.weights.array() > 0).count());
    EXPECT_LE(fit.nonzero, previous) << "alpha " << alpha;
    previous = fit.nonzero;
    counts.push_back(fit.nonzero);
  }
  EXPECT_EQ(counts.front(), 5);  // no L1: all five targets of the truth
  EXPECT_LT(counts.back(), 5);   // strong L1 drops some
}

TEST(PerceptualFit, ReferenceFromAnotherTopologyFitsCloseToTheSourceWeights) {
  const Rig rig = make_sample_face();
  const Rig remeshed = testing::subdivided_rig(rig);
  ASSERT_NE(remeshed.num_vertices(), rig.num_vertices());
  // The displacement statistics: they measure the same deformation on both meshes
  // (the normal statistics shift with resolution, see the README).
  const LearnedMetric metric = metric_on(rig, first_features(3 * kNumStatistics));
  const Eigen::VectorXd truth = sample_weights();
  const FitReference ref = reference_from_rig(rig, remeshed, truth, {}, "--weights");
  EXPECT_FALSE(ref.has_positions());
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {});
  expect_feasible(rig, fit.weights);
  EXPECT_LT((fit.weights - truth).cwiseAbs().maxCoeff(), 0.05) << fit.weights.transpose();
  EXPECT_EQ(fit.vertex_rms, -1.0);
  // And a mesh of that topology with its own neutral gives the same kind of reference.
  Mesh face = remeshed.neutral;
  face.vertices = blend(remeshed, truth);
  EXPECT_THROW(reference_from_mesh(rig, face, nullptr, {}, "face.obj"), InputError);
  EXPECT_NO_THROW(reference_from_mesh(rig, face, &remeshed.neutral, {}, "face.obj"));
}

TEST(PerceptualFit, ReportsProgressAndStopsWhenCancelled) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = shape_metric(rig);
  const FitReference ref = reference_from_positions(rig, blend(rig, sample_weights()), {}, "truth");
  std::atomic<bool> cancel{false};
  std::vector<double> fractions;
  PerceptualFitOptions opt;
  opt.cancel = &cancel;
  opt.progress = [&](const FitProgress& p) {
    fractions.push_back(p.fraction);
    if (p.iteration >= 2) cancel = true;
  };
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {}, opt);
  EXPECT_TRUE(fit.cancelled);
  EXPECT_EQ(fit.message, "cancelled");
  expect_feasible(rig, fit.weights);
  EXPECT_LE(fit.objective, fit.best_start_objective);
  ASSERT_FALSE(fractions.empty());
  EXPECT_EQ(fractions.back(), 1.0);
  for (size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]);
  // Only the first start ran, and only a few iterations of it.
  int optimized = 0;
  for (const FitStart& s : fit.starts) optimized += s.optimized;
  EXPECT_EQ(optimized, 1);
}

TEST(PerceptualFit, RejectsMetricsAndStartsItCannotUse) {
  const Rig rig = make_sample_face();
  const FitReference ref = reference_from_positions(rig, blend(rig, sample_weights()), {}, "truth");
  LearnedMetric other = shape_metric(rig);
  other.feature_names.resize(10);
  other.weights.conservativeResize(10);
  EXPECT_THROW(fit_perceptual(rig, ref, other, {}), InputError);
  PerceptualFitOptions opt;
  opt.initial_weights = Eigen::VectorXd::Constant(5, 0.5);  // sums to 2.5 on a simplex rig
  EXPECT_THROW(fit_perceptual(rig, ref, shape_metric(rig), {}, opt), InputError);
  opt.initial_weights.reset();
  opt.alpha = -1;
  EXPECT_THROW(fit_perceptual(rig, ref, shape_metric(rig), {}, opt), InputError);
}

}  // namespace
}  // namespace blendmetric
