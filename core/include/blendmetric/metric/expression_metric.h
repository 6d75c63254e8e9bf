// One interface to every distance between expressions of a rig: the learned
// perceptual metric (metric.json) and the paper's baselines. Used by `distance`,
// `matrix`, the fitting assistant and the Studio.
#pragma once

#include <memory>
#include <string>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/rig.h"
#include "blendmetric/run/run_control.h"

namespace blendmetric {

// Features a learned metric is applied to: the 55 names, optionally followed by the
// rig's target names (a perceptual + parametric metric). Throws InputError naming
// `source` if the metric was learned on another feature set.
Eigen::VectorXd metric_input(const LearnedMetric& metric, const Eigen::VectorXd& features,
                             const Eigen::VectorXd& weights, const Rig& rig,
                             const std::string& source);
void check_metric_matches(const LearnedMetric& metric, const Rig& rig, const std::string& source);
// Whether the metric's features are the paper's 55 followed by the region features.
bool uses_region_features(const LearnedMetric& metric);
// `options` computing what the metric needs: only the weighed fields (options_for), and
// the region features when the metric has them.
FeatureOptions metric_feature_options(const LearnedMetric& metric, const FeatureOptions& options);

// The shipped default metric (assets/metrics/ict-panels-v4.json): learned from two
// AI-observer panels' 3,000 judgments on the ICT-FaceKit neutral (the emotion mixes and
// the ARKit poses), on the paper's and the region features with a Euclidean floor, for
// ICT-FaceKit's mesh; on other meshes its metric for other meshes (ict-panels-v3, the
// region features alone, the same labels) applies. Provenance inside.
LearnedMetric default_metric();
// How a metric is named to users: "learned from <observers>", shortened for the
// AI-observer panel to "learned from an AI-observer panel".
std::string metric_provenance(const LearnedMetric& metric);
// The same for a metric adapt_metric returned, with what it did: "...; its metric for
// other meshes" when `other_mesh`, "...; feature ranges refit on this rig" when `refit`.
std::string adapted_metric_name(const LearnedMetric& adapted, bool refit, bool other_mesh);

// Applies a metric learned on one face to `rig`. The feature weights carry over. A
// rig-span metric (FeatureScaling::kRigSpan) is rescaled by `rig`'s own span set
// (rig_span.h) unless its fingerprint is the rig's. A min-max metric's ranges do not carry over
// either, since the statistics of curvature and displacement depend on the mesh: unless the
// metric's fingerprint is the rig's own, the ranges are refit on a calibration set of the rig — its
// neutral and each target at weights 0.5 and 1 — so a range spans the rig's own
// neutral-to-full-expression variation, as the stored ranges did on the training face. Parametric
// columns keep their stored ranges, and so do features of zero weight (only the fields the metric
// uses are computed). A feature whose refit range is below kNegligibleRangeShare of its stored one
// does not vary on this rig (on a symmetric face the mean left-right displacement is rounding
// noise) and gets an empty range, so it maps to 0 and drops out of the distance. `refit` receives
// whether the ranges were refit. A metric with `other_meshes` applied to a rig whose
// mesh_fingerprint is not its own is replaced by that metric (adapted the same way) and
// `other_mesh` receives true.
inline constexpr double kNegligibleRangeShare = 1e-6;
LearnedMetric adapt_metric(const LearnedMetric& metric, const Rig& rig,
                           const FeatureOptions& options, bool* refit = nullptr,
                           bool* other_mesh = nullptr);

// Distance matrix over rows of `weights` by name: "euclidean", "parametric",
// "dominant", "uniform" (min-max normalised features over these rows, W = I), a path
// to metric.json, or "default" (the shipped metric); learned metrics go through
// adapt_metric. Indexed [reference][other]. `label` receives a human name. Progress is
// stage "features" (one extraction per row, the work); cancelled, it throws Cancelled.
Eigen::MatrixXd distance_matrix(const Rig& rig, const Eigen::MatrixXd& weights,
                                const std::string& metric, const FeatureOptions& options,
                                std::string* label = nullptr, const RunControl& control = {});

}  // namespace blendmetric
