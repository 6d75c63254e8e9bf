// The one fit sequence both front ends run: options checked by field, the geometric
// answer first and then Eq. 8 from it, a summary that says how the run ended.
#include "blendmetric/assistant/reference_fit.h"

#include <gtest/gtest.h>

#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/sample_face.h"

namespace blendmetric {
namespace {

std::string message_of(const ReferenceFitOptions& o) {
  const Rig rig = make_sample_face();
  const LearnedMetric metric = adapt_metric(default_metric(), rig, {});
  const FitReference ref = reference_from_positions(rig, rig.neutral.vertices, metric_feature_options(metric, {}), "n");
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
  EXPECT_LE(p.distance, p.geometric_perceptual_distance + 1e-12) << "the geometric answer was a start";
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
  const FitReference ref = reference_from_positions(rig, blend(rig, truth), features, "truth");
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
