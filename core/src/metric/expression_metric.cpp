#include "blendmetric/metric/expression_metric.h"

#include <cmath>

#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/features/rig_span.h"
#include "blendmetric/io/embedded_assets.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/rig/rig_fingerprint.h"

namespace blendmetric {

bool uses_region_features(const LearnedMetric& m) {
  return m.feature_names.size() >= static_cast<size_t>(kNumAllFeatures) &&
         m.feature_names[kNumFeatures] == region_feature_names().front();
}

FeatureOptions metric_feature_options(const LearnedMetric& m, const FeatureOptions& options) {
  FeatureOptions o = options_for(options, attributes_used(m.weights));
  o.region_features = uses_region_features(m);
  return o;
}

void check_metric_matches(const LearnedMetric& m, const Rig& rig, const std::string& source) {
  const auto& names = uses_region_features(m) ? all_feature_names() : feature_names();
  const size_t nf = names.size();
  bool ok = m.feature_names.size() == nf || m.feature_names.size() == nf + rig.target_names.size();
  for (size_t j = 0; ok && j < m.feature_names.size(); ++j) {
    ok = m.feature_names[j] == (j < nf ? names[j] : rig.target_names[j - nf]);
  }
  if (!ok) {
    throw InputError(
        source, 0,
        "the metric was learned on another feature set (" + std::to_string(m.feature_names.size()) +
            " features; this rig gives the 55 paper features or the " +
            std::to_string(kNumAllFeatures) + " paper and region features" +
            (rig.num_targets() ? ", optionally followed by its " +
                                     std::to_string(rig.num_targets()) + " target weights"
                               : std::string()) +
            ")");
  }
}

LearnedMetric default_metric() {
  const std::string* text = find_embedded_asset("metrics/ict-panels-v4.json");
  if (!text) throw InputError("the default metric is missing from this build");
  return parse_metric(*text, "default metric (ict-panels-v4)");
}

std::string metric_provenance(const LearnedMetric& m) {
  if (m.observers.empty()) return "learned from unknown observers";
  if (m.observers.find("AI vision-model") != std::string::npos ||
      m.observers.find("AI-observer") != std::string::npos) {
    return "learned from an AI-observer panel";
  }
  return "learned from " + m.observers;
}

std::string adapted_metric_name(const LearnedMetric& adapted, bool refit, bool other_mesh) {
  return metric_provenance(adapted) + (other_mesh ? "; its metric for other meshes" : "") +
         (refit ? "; feature ranges refit on this rig" : "");
}

LearnedMetric adapt_metric(const LearnedMetric& metric, const Rig& rig,
                           const FeatureOptions& options, bool* refit, bool* other_mesh) {
  if (other_mesh) *other_mesh = false;
  if (metric.other_meshes && metric.mesh_fingerprint != mesh_fingerprint(rig)) {
    if (other_mesh) *other_mesh = true;
    return adapt_metric(*metric.other_meshes, rig, options, refit);
  }
  check_metric_matches(metric, rig, "metric");
  if (refit) *refit = false;
  if (!metric.rig_fingerprint.empty() && metric.rig_fingerprint == rig_fingerprint(rig))
    return metric;
  LearnedMetric m = metric;
  // Only the fields the metric weighs are computed; the others keep their stored ranges.
  const AttributeMask used = attributes_used(metric.weights);
  const FeatureOptions fo = metric_feature_options(metric, options);
  const int nf = fo.region_features ? kNumAllFeatures : kNumFeatures;
  const bool span = metric.ranges.scaling == FeatureScaling::kRigSpan;
  FeatureRanges r;
  if (span) {
    r = rig_span_ranges(rig, fo);
  } else {
    const int n = rig.num_targets();
    FeatureExtractor fx(rig, fo);
    Eigen::MatrixXd f(2 * n + 1, nf);
    f.row(0) = fx.compute(Eigen::VectorXd::Zero(n)).transpose();
    for (int k = 0; k < n; ++k) {
      for (int s = 0; s < 2; ++s) {
        Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
        w[k] = s == 0 ? 0.5 : 1.0;
        f.row(1 + 2 * k + s) = fx.compute(w).transpose();
      }
    }
    r = fit_ranges(f, feature_names(fo));
  }
  for (int j = 0; j < nf; ++j) {
    if (j < kNumFeatures && !used[static_cast<size_t>(j / kNumStatistics)]) continue;
    m.ranges.min[j] = r.min[j];
    if (span) {
      m.ranges.max[j] = r.max[j];
      continue;
    }
    // A feature that hardly varies on this rig (the left-right mean displacement of a
    // symmetric face: a refit range of rounding noise, 1e-20) would have its noise
    // scaled up by 1 / range; it carries no information here, so it gets an empty
    // range (every value maps to 0) instead.
    const double stored = metric.ranges.max[j] - metric.ranges.min[j];
    m.ranges.max[j] = r.max[j] - r.min[j] <= kNegligibleRangeShare * stored ? r.min[j] : r.max[j];
  }
  if (refit) *refit = true;
  return m;
}

Eigen::VectorXd metric_input(const LearnedMetric& m, const Eigen::VectorXd& features,
                             const Eigen::VectorXd& weights, const Rig& rig,
                             const std::string& source) {
  check_metric_matches(m, rig, source);
  if (m.num_features() == static_cast<int>(features.size())) return features;
  Eigen::VectorXd x(features.size() + weights.size());
  x << features, weights;
  return x;
}

Eigen::MatrixXd distance_matrix(const Rig& rig, const Eigen::MatrixXd& weights,
                                const std::string& metric, const FeatureOptions& options,
                                std::string* label, const RunControl& control) {
  auto named = [&](const char* l) {
    if (label) *label = l;
  };
  if (metric == "euclidean") {
    named("Euclidean (mean vertex distance)");
    return euclidean_distance_matrix(rig, weights);
  }
  if (metric == "parametric") {
    named("Parametric (blend weights)");
    return parametric_distance_matrix(weights);
  }
  if (metric == "dominant") {
    named("Dominant target");
    return dominant_target_distance_matrix(weights);
  }
  const bool uniform = metric == "uniform";
  LearnedMetric m;
  bool other_mesh = false;
  if (!uniform) {
    m = metric == "default" ? default_metric() : load_metric(metric);
    check_metric_matches(m, rig, metric);
    m = adapt_metric(m, rig, options, nullptr, &other_mesh);
  }
  FeatureExtractor fx(rig, uniform ? options : metric_feature_options(m, options));
  Eigen::MatrixXd f(weights.rows(), fx.num_features());
  // The features are the work (one extraction per expression); the pairs are cheap.
  for (Eigen::Index i = 0; i < weights.rows(); ++i) {
    if (control.cancelled()) throw Cancelled("distance matrix");
    f.row(i) = fx.compute(weights.row(i).transpose()).transpose();
    control.report("features", static_cast<double>(i + 1) / static_cast<double>(weights.rows()));
  }
  if (uniform) {
    named("Uniform weight (normalised features)");
    Eigen::MatrixXd n = f;
    apply_ranges(fit_ranges(f, feature_names()), n);
    return weighted_feature_distance_matrix(n, Eigen::VectorXd::Ones(kNumFeatures));
  }
  if (label) *label = "Perceptual (" + adapted_metric_name(m, false, other_mesh) + ")";
  // Each row normalised once, and only the weighed features kept (times sqrt(w)), so a
  // pair costs one short difference: a 10,000-expression library is 5e7 pairs.
  const Eigen::Index m_rows = weights.rows();
  std::vector<Eigen::Index> active;
  for (Eigen::Index j = 0; j < m.weights.size(); ++j) {
    if (m.weights[j] > 0) active.push_back(j);
  }
  Eigen::MatrixXd y(static_cast<Eigen::Index>(active.size()), m_rows);  // one column per expression
  for (Eigen::Index i = 0; i < m_rows; ++i) {
    Eigen::VectorXd x =
        metric_input(m, f.row(i).transpose(), weights.row(i).transpose(), rig, metric);
    apply_ranges(m.ranges, x);
    for (size_t k = 0; k < active.size(); ++k) {
      y(static_cast<Eigen::Index>(k), i) = std::sqrt(m.weights[active[k]]) * x[active[k]];
    }
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m_rows, m_rows);
  for (Eigen::Index i = 0; i < m_rows; ++i) {
    for (Eigen::Index j = i + 1; j < m_rows; ++j) d(i, j) = d(j, i) = (y.col(i) - y.col(j)).norm();
  }
  // Finite weights can still overflow a distance (weights of 1e300).
  if (!d.allFinite()) {
    throw InputError(metric, 0,
                     "field 'weights': a distance overflows (weights too large to be a metric)");
  }
  return d;
}

}  // namespace blendmetric
