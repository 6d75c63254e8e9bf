#include "blendmetric/studio/expression_matrices.h"

#include <algorithm>

#include "blendmetric/evaluation/clustering.h"
#include "blendmetric/evaluation/embedding.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/metric/expression_metric.h"

namespace blendmetric::studio {

void compute_expression_matrices(const Rig& rig, const LearnedMetric& metric,
                                 const FeatureOptions& features, int clusters_k,
                                 ExpressionMatrices& m, JobControl& control) {
  const Eigen::MatrixXd& W = m.set.weights;
  const Eigen::Index n = W.rows();
  FeatureExtractor fx(rig, features);
  std::vector<Eigen::VectorXd> x(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    if (control.cancel) return;
    const Eigen::VectorXd w = W.row(i).transpose();
    x[static_cast<size_t>(i)] = metric_input(metric, fx.compute(w), w, rig, "metric");
    control.progress = 0.9 * static_cast<double>(i + 1) / static_cast<double>(n);
  }
  // Eq. 6 is symmetric with a zero diagonal: each pair once.
  m.perceptual = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      m.perceptual(i, j) = m.perceptual(j, i) =
          metric.distance(x[static_cast<size_t>(i)], x[static_cast<size_t>(j)]);
    }
  }
  if (control.cancel) return;
  m.euclidean = euclidean_distance_matrix(rig, W);
  m.parametric = parametric_distance_matrix(W);
  if (n >= 3) {
    m.mds = classical_mds(m.perceptual, 2);
    m.clusters = cluster_embedding(m.mds, clusters_k);
  }
  control.progress = 1.0;
}

std::vector<int> cluster_embedding(const Eigen::MatrixXd& mds, int k) {
  KMeansOptions ko;
  ko.k = std::min<int>(k, static_cast<int>(mds.rows()));
  return kmeans(mds, ko).assignment;
}

}  // namespace blendmetric::studio
