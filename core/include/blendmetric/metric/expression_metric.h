// One interface to every distance between expressions of a rig: the learned
// perceptual metric (metric.json) and the paper's baselines. Used by `distance`,
// `matrix`, the fitting assistant and the Studio.
#pragma once

#include <memory>
#include <string>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

// Features a learned metric is applied to: the 55 names, optionally followed by the
// rig's target names (a perceptual + parametric metric). Throws InputError naming
// `source` if the metric was learned on another feature set.
Eigen::VectorXd metric_input(const LearnedMetric& metric, const Eigen::VectorXd& features,
                             const Eigen::VectorXd& weights, const Rig& rig, const std::string& source);
void check_metric_matches(const LearnedMetric& metric, const Rig& rig, const std::string& source);

// Distance matrix over rows of `weights` by name: "euclidean", "parametric",
// "dominant", "uniform" (min-max normalised features over these rows, W = I), or a
// path to metric.json. Indexed [reference][other]. `label` receives a human name.
Eigen::MatrixXd distance_matrix(const Rig& rig, const Eigen::MatrixXd& weights, const std::string& metric,
                                const FeatureOptions& options, std::string* label = nullptr);

}  // namespace blendmetric
