#include "blendmetric/metric/baseline_distances.h"

#include "blendmetric/metric/vertex_distance.h"

namespace blendmetric {

Eigen::MatrixXd euclidean_distance_matrix(const Rig& rig, const Eigen::MatrixXd& weights) {
  const VertexDistance dist(rig);
  const Eigen::Index m = weights.rows();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) {
      d(i, j) = d(j, i) = dist(weights.row(i).transpose(), weights.row(j).transpose());
    }
  }
  return d;
}

Eigen::MatrixXd parametric_distance_matrix(const Eigen::MatrixXd& p) {
  return weighted_feature_distance_matrix(p, Eigen::VectorXd::Ones(p.cols()));
}

Eigen::MatrixXd dominant_target_distance_matrix(const Eigen::MatrixXd& p) {
  const Eigen::Index m = p.rows();
  Eigen::MatrixXd d(m, m);
  for (Eigen::Index r = 0; r < m; ++r) {
    Eigen::Index k = 0;
    p.row(r).maxCoeff(&k);  // Eigen returns the first maximum
    for (Eigen::Index x = 0; x < m; ++x) d(r, x) = std::abs(p(x, k) - p(r, k));
  }
  return d;
}

Eigen::MatrixXd weighted_feature_distance_matrix(const Eigen::MatrixXd& f,
                                                 const Eigen::VectorXd& w) {
  const Eigen::Index m = f.rows();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) {
      d(i, j) = d(j, i) = std::sqrt((f.row(i) - f.row(j)).array().square().matrix().dot(w));
    }
  }
  return d;
}

}  // namespace blendmetric
