// The perceptual fit (Eq. 8) on references made by rigs with known weights.
#include "blendmetric/assistant/perceptual_fit.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <numeric>

#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"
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

// A metric on all 55 features weighs curvature and saliency: the starts are screened on
// the displacement and normal features, the best point refined on all of them. It must
// reach the true weights as the fit of every start on the full metric does.
TEST(PerceptualFit, AMetricOnCurvatureAndSaliencyIsScreenedAndStillReachesTheTruth) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = metric_on(rig, first_features(kNumFeatures));
  const Eigen::VectorXd truth = sample_weights();
  const FitReference ref = reference_from_positions(rig, blend(rig, truth), {}, "truth");
  PerceptualFitOptions screen;
  screen.num_starts = 1;  // the best generic start (one run on the full metric is slow)
  PerceptualFitOptions full = screen;
  full.screen = false;
  const PerceptualFitSummary screened = fit_perceptual(rig, ref, metric, {}, screen);
  const PerceptualFitSummary unscreened = fit_perceptual(rig, ref, metric, {}, full);
  EXPECT_TRUE(screened.screened);
  EXPECT_FALSE(unscreened.screened);
  for (const PerceptualFitSummary* fit : {&screened, &unscreened}) {
    expect_feasible(rig, fit->weights);
    EXPECT_LT(fit->distance, 1e-3 * fit->distance_before);
    EXPECT_LT((fit->weights - truth).cwiseAbs().maxCoeff(), 0.01) << fit->weights.transpose();
    EXPECT_LE(fit->objective, fit->best_start_objective);
  }
  // A metric without them is never screened.
  EXPECT_FALSE(fit_perceptual(rig, ref, shape_metric(rig), {}).screened);
}

// Secant mode: the first Jacobian is the differenced one; the next keeps the exact rows
// (displacement, normals) and makes the others satisfy Broyden's secant equation
// J1 (w1 - w0) = r(w1) - r(w0) (the residuals are linear in the features: min-max
// ranges, no soft clamp), at the cost of one differenced Jacobian instead of two.
TEST(PerceptualFit, TheSecantJacobianKeepsTheExactRowsAndSatisfiesTheSecantEquation) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = metric_on(rig, first_features(kNumFeatures));
  const FitReference ref = reference_from_positions(rig, blend(rig, sample_weights()), {}, "ref");
  PerceptualObjective secant(rig, ref.features, metric, {}, 0.0),
      full(rig, ref.features, metric, {}, 0.0);
  secant.set_secant(true);
  Eigen::VectorXd w0(5), w1(5), r0, r1, r1_full;
  w0 << 0.1, 0.2, 0.05, 0.1, 0.1;
  w1 = w0 + Eigen::VectorXd((Eigen::VectorXd(5) << 0.02, -0.01, 0.03, 0.0, 0.01).finished());
  Eigen::MatrixXd j0, j0_full, j1, j1_full;
  secant.residuals(w0, r0, &j0);
  full.residuals(w0, r0, &j0_full);
  EXPECT_EQ(j0, j0_full);
  secant.residuals(w1, r1, &j1);
  full.residuals(w1, r1_full, &j1_full);
  EXPECT_EQ(r1, r1_full);
  EXPECT_EQ(secant.differenced_jacobians(), 1);
  EXPECT_EQ(full.differenced_jacobians(), 2);
  const Eigen::VectorXd step = w1 - w0, change = r1 - r0;
  int exact = 0, updated = 0;
  for (Eigen::Index i = 0; i < j1.rows(); ++i) {
    if (j1.row(i) == j1_full.row(i)) {
      ++exact;
      continue;
    }
    ++updated;
    EXPECT_NEAR(j1.row(i).dot(step), change[i], 1e-9 * (1 + std::abs(change[i]))) << i;
  }
  EXPECT_GE(exact, 6 * kNumStatistics - 6);  // the displacement and normal rows
  EXPECT_GE(updated, 10);
  // (No closeness to the Jacobian differenced at w1 is claimed: over this step the
  // medians and moments of the curvature and saliency change which landmarks lead them,
  // and the differenced Jacobian itself moves by about its own size.)
}

// The fit's refinement with the secant Jacobian differences once and ends as close as
// the refinement that differences every Jacobian; the generic starts are ranked on the
// screen, so those not optimised were never evaluated on the full metric (NaN).
TEST(PerceptualFit, TheSecantRefinementDifferencesOnceAndEndsAsClose) {
  const Rig rig = make_sample_face();
  LearnedMetric all;
  all.feature_names = all_feature_names();
  all.weights = Eigen::VectorXd::Ones(kNumAllFeatures);
  all.ranges = {all_feature_names(), Eigen::VectorXd::Zero(kNumAllFeatures),
                Eigen::VectorXd::Ones(kNumAllFeatures), FeatureScaling::kRigSpan};
  const LearnedMetric metric = adapt_metric(all, rig, {});
  const FitReference ref =
      reference_from_positions(rig, testing::off_span_blend(rig, sample_weights()),
                               metric_feature_options(metric, {}), "off span");
  PerceptualFitOptions secant;
  secant.geometric_start = fit_geometric(rig, ref.positions).weights;
  PerceptualFitOptions full = secant;
  full.secant_refinement = false;
  const PerceptualFitSummary a = fit_perceptual(rig, ref, metric, {}, secant);
  const PerceptualFitSummary b = fit_perceptual(rig, ref, metric, {}, full);
  ASSERT_TRUE(a.screened);
  EXPECT_EQ(a.differenced_jacobians, 1);
  EXPECT_GT(b.differenced_jacobians, 1);
  EXPECT_LT(a.objective, a.best_start_objective);
  EXPECT_LE(a.objective, b.objective * (1 + 1e-2))
      << "secant " << a.objective << ", full " << b.objective;
  int optimized = 0;
  for (const FitStart& s : a.starts) {
    if (s.optimized) {
      ++optimized;
      EXPECT_TRUE(std::isfinite(s.objective)) << s.name;
      EXPECT_LE(a.objective, s.objective) << s.name;
    } else if (s.name != "geometric") {
      EXPECT_TRUE(std::isnan(s.objective)) << s.name << " was evaluated on the full metric";
    }
  }
  EXPECT_EQ(optimized, secant.num_starts);
}

TEST(PerceptualFit, DefaultMetricFitIsNeverWorseThanItsStartsAndStaysFeasibleOnABoxRig) {
  Rig rig = make_sample_face();
  rig.constraint = WeightConstraint::kBox;
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  Eigen::VectorXd truth(5);
  truth << 0.8, 0.0, 0.6, 1.0, 0.2;  // sum 2.6: only the box allows it
  // Off the rig's span, so no start is already the answer and every run is made.
  const FitReference ref = reference_from_positions(rig, testing::off_span_blend(rig, truth),
                                                    metric_feature_options(metric, {}), "truth");
  PerceptualFitOptions opt;
  opt.geometric_start = fit_geometric(rig, ref.positions).weights;
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {}, opt);
  expect_feasible(rig, fit.weights);
  PerceptualObjective objective(rig, ref.features, metric, {}, 0.0);
  EXPECT_GT(fit.iterations, 0);
  // Never worse than a start, up to the tie within which the geometric answer is preferred.
  const double tie =
      kPerceptualTie * std::max(fit.distance_before, objective.distance(Eigen::VectorXd::Zero(5)));
  for (const FitStart& s : fit.starts) EXPECT_LE(fit.objective, s.objective + tie) << s.name;
  EXPECT_EQ(fit.starts[0].name, "geometric");
  EXPECT_TRUE(fit.starts[0].optimized);
}

// A reference the rig reproduces: the geometric start is within the tie of D = 0, so it is
// the answer without a solver run, and the fit from every other start (no anchor given)
// finds nothing closer.
TEST(PerceptualFit, AReferenceTheGeometricStartReproducesIsAnsweredWithoutARun) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  const FitReference ref = reference_from_positions(rig, blend(rig, sample_weights()),
                                                    metric_feature_options(metric, {}), "truth");
  PerceptualFitOptions opt;
  opt.geometric_start = fit_geometric(rig, ref.positions).weights;
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {}, opt);
  EXPECT_EQ(fit.iterations, 0);
  EXPECT_EQ(fit.best_start, "geometric");
  EXPECT_TRUE(fit.converged);
  EXPECT_NE(fit.message.find("reproduces the reference"), std::string::npos) << fit.message;
  ASSERT_EQ(fit.starts.size(), 1u) << "no other start is evaluated";
  EXPECT_FALSE(fit.starts[0].optimized);
  EXPECT_LT((fit.weights - sample_weights()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(fit.weights[2], 0.0) << "rounding-level weights snapped";

  const PerceptualFitSummary searched = fit_perceptual(rig, ref, metric, {});
  EXPECT_GT(searched.iterations, 0);
  const double tie = kPerceptualTie * searched.distance_before;
  EXPECT_LE(fit.distance, searched.distance + tie);
}

// Where the metric is flat, the fit stays with the geometric answer. A target that moves
// only vertices outside the feature region is invisible to every feature: the user's
// current weights, the true ones with that target at 1 (a visibly different face), are
// exactly as close perceptually, and must not be the answer.
TEST(PerceptualFit, WhereTheMetricIsFlatTheFitKeepsTheGeometricAnswer) {
  Rig rig = make_sample_face();
  rig.constraint = WeightConstraint::kBox;
  // The feature region: the front of the head (z above the median); the hidden target
  // moves the back.
  std::vector<double> z(static_cast<size_t>(rig.num_vertices()));
  for (int v = 0; v < rig.num_vertices(); ++v)
    z[static_cast<size_t>(v)] = rig.neutral.vertices(v, 2);
  std::vector<double> sorted = z;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double mid = sorted[sorted.size() / 2];
  Positions hidden = rig.neutral.vertices;
  for (int v = 0; v < rig.num_vertices(); ++v) {
    if (z[static_cast<size_t>(v)] > mid) {
      rig.feature_region.push_back(v);
    } else {
      hidden(v, 1) += 0.05;
    }
  }
  // The face's regions, restricted to the feature region.
  const std::vector<int> regions = rig.regions;
  for (int& g : rig.regions) g = -1;
  for (int v : rig.feature_region)
    rig.regions[static_cast<size_t>(v)] = regions[static_cast<size_t>(v)];
  add_target(rig, "hidden", hidden);
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(6);
  truth << 0.5, 0.0, 0.0, 0.3, 0.0, 0.0;
  Positions reference = blend(rig, truth);
  const FitReference ref =
      reference_from_positions(rig, reference, metric_feature_options(metric, {}), "truth");
  PerceptualFitOptions opt;
  opt.geometric_start = fit_geometric(rig, ref.positions).weights;
  Eigen::VectorXd shown = truth;
  shown[5] = 1;
  opt.initial_weights = shown;
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {}, opt);
  ASSERT_EQ(fit.starts[0].name, "initial");
  EXPECT_LT(fit.starts[0].objective, 1e-6 * fit.distance_before + 1e-9)
      << "the test needs a second, equally close answer";
  EXPECT_LT(opt.geometric_start->coeff(5), 1e-6);
  EXPECT_LE(fit.weights[5], 1e-6) << "the invisible target moved";
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(fit.weights[k], truth[k], 1e-3) << rig.target_names[static_cast<size_t>(k)];
}

// The case from the Studio: on ICT-FaceKit, jawOpen 0.4, both smiles 0.6, both
// browInnerUp 0.3. The fit must give those weights back and leave the lids open.
TEST(PerceptualFit, IctReferenceIsRecoveredWithTheEyesOpen) {
  const auto ict = testing::ict_facekit_path();
  if (ict.empty()) GTEST_SKIP() << "ICT-FaceKit is not in ../shared";
  const Rig rig = load_rig(ict);
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(rig.num_targets());
  for (const auto& [name, w] :
       std::vector<std::pair<std::string, double>>{{"jawOpen", 0.4},
                                                   {"mouthSmile_L", 0.6},
                                                   {"mouthSmile_R", 0.6},
                                                   {"browInnerUp_L", 0.3},
                                                   {"browInnerUp_R", 0.3}}) {
    ASSERT_GE(rig.target_index(name), 0) << name;
    truth[rig.target_index(name)] = w;
  }
  const FitReference ref =
      reference_from_positions(rig, blend(rig, truth), metric_feature_options(metric, {}), "truth");
  PerceptualFitOptions opt;
  opt.geometric_start = fit_geometric(rig, ref.positions).weights;
  const PerceptualFitSummary fit = fit_perceptual(rig, ref, metric, {}, opt);
  EXPECT_LE(fit.weights[rig.target_index("eyeBlink_L")], 1e-3);
  EXPECT_LE(fit.weights[rig.target_index("eyeBlink_R")], 1e-3);
  for (int k = 0; k < rig.num_targets(); ++k) {
    EXPECT_NEAR(fit.weights[k], truth[k], 1e-3) << rig.target_names[static_cast<size_t>(k)];
  }
  std::string moved;
  for (int k = 0; k < rig.num_targets(); ++k) {
    if (fit.weights[k] > 0 && truth[k] == 0)
      moved +=
          " " + rig.target_names[static_cast<size_t>(k)] + "=" + std::to_string(fit.weights[k]);
  }
  EXPECT_EQ(fit.nonzero, 5) << "from " << fit.best_start << ":" << moved;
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
