#include "blendmetric/metric/typical_distance.h"

#include "blendmetric/features/statistics.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/metric/vertex_distance.h"

namespace blendmetric {

namespace {
double median_of(const std::vector<double>& v) { return describe(v.data(), v.size()).median; }
}  // namespace

TypicalDistances typical_distances(const Rig& rig, const LearnedMetric& metric,
                                   const FeatureOptions& options, const RunControl& control) {
  TypicalDistances out;
  const int n = rig.num_targets();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  FeatureExtractor fx(rig, options);
  const VertexDistance euclidean(rig);
  const Eigen::VectorXd neutral = metric_input(metric, fx.compute(zero), zero, rig, "metric");
  for (int k = 0; k < n; ++k) {
    if (control.cancelled()) throw Cancelled("typical distances");
    control.report("targets", static_cast<double>(k) / n);
    const Eigen::VectorXd w = Eigen::VectorXd::Unit(n, k);
    out.euclidean.push_back(euclidean(zero, w));
    out.parametric.push_back(1.0);  // |e_k - 0|
    out.perceptual.push_back(
        metric.distance(metric_input(metric, fx.compute(w), w, rig, "metric"), neutral));
  }
  out.median_euclidean = median_of(out.euclidean);
  out.median_parametric = median_of(out.parametric);
  out.median_perceptual = median_of(out.perceptual);
  control.report("targets", 1.0);
  return out;
}

}  // namespace blendmetric
