// The one fit sequence both front ends run: options checked by field, the geometric
// answer first and then Eq. 8 from it, a summary that says how the run ended.
#include "blendmetric/assistant/reference_fit.h"

#include <gtest/gtest.h>

#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/sample_face.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

std::string message_of(const ReferenceFitOptions& o) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  const FitReference ref =
      reference_from_positions(rig, rig.neutral.vertices, metric_feature_options(metric, {}), "n");
  try {
    fit_to_reference(rig, ref, metric, metric_feature_options(metric, {}), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReferenceFit, BadOptionsNameTheirField) {
  ReferenceFitOptions o;
  o.alpha = -1;
  EXPECT_EQ(o.invalid().rfind("alpha:", 0), 0u);
  EXPECT_EQ(message_of(o).rfind("alpha:", 0), 0u);
  o.alpha = 0;
  o.starts = 0;
  EXPECT_EQ(message_of(o).rfind("starts:", 0), 0u);
  o.starts = 1;
  EXPECT_EQ(o.invalid(), "");
}

TEST(ReferenceFit, GeometricThenPerceptualRecoversABlendAndReportsIt) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  const FeatureOptions features = metric_feature_options(metric, {});
  Eigen::VectorXd truth(5);
  truth << 0.3, 0.0, 0.2, 0.0, 0.1;
  const FitReference ref = reference_from_positions(rig, blend(rig, truth), features, "truth");
  std::vector<std::string> stages;
  ReferenceFitOptions o;
  o.solver = FitSolver::kGeometric;
  o.progress = [&](const std::string& stage, double) { stages.push_back(stage); };
  const ReferenceFitSummary g = fit_to_reference(rig, ref, metric, features, o);
  ASSERT_TRUE(g.geometric);
  EXPECT_FALSE(g.perceptual);
  EXPECT_LT((g.weights - truth).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(g.nonzero, 3);
  EXPECT_EQ(g.termination, FitTermination::kConverged);
  EXPECT_EQ(g.brief_report().rfind("geometric fit: vertex RMS", 0), 0u) << g.brief_report();
  EXPECT_EQ(stages.front(), "geometric");

  o.solver = FitSolver::kPerceptual;
  const ReferenceFitSummary p = fit_to_reference(rig, ref, metric, features, o);
  ASSERT_TRUE(p.perceptual && p.geometric);
  EXPECT_LE(p.distance, p.geometric_perceptual_distance + 1e-12)
      << "the geometric answer was a start";
  EXPECT_EQ(p.weights, p.perceptual->weights);
  const std::string r = p.brief_report();
  EXPECT_EQ(r.rfind("perceptual fit: distance", 0), 0u) << r;
  EXPECT_NE(r.find("; geometric answer: distance"), std::string::npos) << r;
  EXPECT_EQ(r.find('\n'), std::string::npos);
}

TEST(ReferenceFit, ACancelledRunSaysSoAndKeepsAFeasibleAnswer) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  const FeatureOptions features = metric_feature_options(metric, {});
  Eigen::VectorXd truth(5);
  truth << 0.1, 0.4, 0.0, 0.2, 0.0;
  // Off the rig's span: a reference the rig reproduces needs no run that could be cancelled.
  const FitReference ref =
      reference_from_positions(rig, testing::off_span_blend(rig, truth), features, "truth");
  std::atomic<bool> cancel{true};
  ReferenceFitOptions o;
  o.cancel = &cancel;
  const ReferenceFitSummary s = fit_to_reference(rig, ref, metric, features, o);
  EXPECT_EQ(s.termination, FitTermination::kCancelled);
  EXPECT_NE(s.brief_report().find("cancelled"), std::string::npos);
  EXPECT_NO_THROW(check_weights(rig, s.weights, "answer"));
}

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

// The sample face (simplex, 5 targets), the shipped metric adapted to it, and a reference
// blended from `truth`.
struct SampleFaceReference {
  explicit SampleFaceReference(const Eigen::VectorXd& w)
      : truth(w), ref(reference_from_positions(rig, blend(rig, truth), features, "truth")) {}
  ReferenceFitSummary fit(const ReferenceFitOptions& o) const {
    return fit_to_reference(rig, ref, metric, features, o);
  }
  Rig rig = make_sample_face();
  LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  FeatureOptions features = metric_feature_options(metric, {});
  Eigen::VectorXd truth;
  FitReference ref;
};

Eigen::VectorXd five(double a, double b, double c, double d, double e) {
  Eigen::VectorXd w(5);
  w << a, b, c, d, e;
  return w;
}

// Fit part of the face: locked targets keep their value, limited ones stay within their
// limits, in the geometric answer and in the perceptual one.
TEST(ReferenceFit, LockedTargetsKeepTheirValueAndLimitsHold) {
  const SampleFaceReference f(five(0.3, 0.0, 0.2, 0.0, 0.1));
  const Rig& rig = f.rig;
  WeightLimits limits = WeightLimits::full(rig);
  limits.lock(1, 0.25);   // the user's value of target 1, kept
  limits.upper[0] = 0.2;  // target 0 may not pass 0.2 (the reference has 0.3)
  ReferenceFitOptions o;
  o.limits = limits;
  Eigen::VectorXd now = Eigen::VectorXd::Zero(5);
  now[1] = 0.25;
  o.initial_weights = now;
  for (FitSolver solver : {FitSolver::kGeometric, FitSolver::kPerceptual}) {
    o.solver = solver;
    const ReferenceFitSummary s = f.fit(o);
    EXPECT_EQ(s.weights[1], 0.25) << s.brief_report();
    EXPECT_LE(s.weights[0], 0.2 + 1e-12);
    EXPECT_GE(s.weights.minCoeff(), 0.0);
    EXPECT_LE(s.weights.sum(), 1.0 + 1e-9);
    EXPECT_EQ(s.locked, 1);
    EXPECT_NE(s.brief_report().find("; 1 target locked"), std::string::npos) << s.brief_report();
    ASSERT_TRUE(s.geometric);
    EXPECT_EQ(s.geometric->weights[1], 0.25);
    EXPECT_LE(s.geometric->weights[0], 0.2 + 1e-12);
  }
}

TEST(ReferenceFit, LockingATargetAtItsTrueValueChangesNothing) {
  const SampleFaceReference f(five(0.3, 0.0, 0.2, 0.0, 0.1));
  ReferenceFitOptions o;
  o.solver = FitSolver::kGeometric;
  WeightLimits limits = WeightLimits::full(f.rig);
  limits.lock(2, 0.2);
  o.limits = limits;
  const ReferenceFitSummary s = f.fit(o);
  EXPECT_LT((s.weights - f.truth).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(s.weights[2], 0.2);
}

TEST(ReferenceFit, EveryTargetLockedGivesTheLockedFace) {
  const SampleFaceReference f(Eigen::VectorXd::Constant(5, 0.1));
  const Eigen::VectorXd held = five(0.1, 0.2, 0.0, 0.3, 0.0);
  WeightLimits limits = WeightLimits::full(f.rig);
  for (int k = 0; k < 5; ++k) limits.lock(k, held[k]);
  ReferenceFitOptions o;
  o.limits = limits;
  const ReferenceFitSummary s = f.fit(o);
  EXPECT_EQ(s.weights, held);
  EXPECT_EQ(s.locked, 5);
}

TEST(ReferenceFit, InvalidLimitsNameTheTarget) {
  const Rig rig = make_sample_face();
  WeightLimits limits = WeightLimits::full(rig);
  limits.lower[3] = 0.6;
  limits.upper[3] = 0.4;
  ReferenceFitOptions o;
  o.limits = limits;
  const std::string m = message_of(o);
  EXPECT_EQ(m, "limits: target '" + rig.target_names[3] + "' has its lower limit above its upper")
      << m;
}

}  // namespace
}  // namespace blendmetric
