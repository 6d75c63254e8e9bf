// An expression set shown in the Studio's Expressions panel, with its distance matrices
// (Euclidean, parametric, perceptual), the 2D MDS of the perceptual one and k-means
// clusters on it; computed off the UI thread.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/expression_set.h"
#include "blendmetric/studio/background_job.h"

namespace blendmetric::studio {

struct ExpressionMatrices {
  ExpressionSet set;
  std::string path;
  Eigen::MatrixXd euclidean, parametric, perceptual;  // [reference][other]; empty until computed
  Eigen::MatrixXd mds;                                // M x 2 of the perceptual matrix
  std::vector<int> clusters;                          // k-means on mds
};

// Fills `m`'s matrices for `m.set` on `rig`: the perceptual one with `metric` (adapted to
// the rig) on `features`, the MDS and `clusters_k` k-means clusters when the set has 3 or
// more expressions. Reports progress through `control` and returns early, leaving `m`
// partly filled, when control.cancel is set.
void compute_expression_matrices(const Rig& rig, const LearnedMetric& metric,
                                 const FeatureOptions& features, int clusters_k,
                                 ExpressionMatrices& m, JobControl& control);

// k-means cluster of each row of `mds` (M x 2), with min(k, M) clusters.
std::vector<int> cluster_embedding(const Eigen::MatrixXd& mds, int k);

}  // namespace blendmetric::studio
