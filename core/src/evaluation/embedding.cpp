#include "blendmetric/evaluation/embedding.h"

#include <Eigen/Eigenvalues>

namespace blendmetric {

Eigen::MatrixXd classical_mds(const Eigen::MatrixXd& D, int dims) {
  const Eigen::Index m = D.rows();
  const Eigen::MatrixXd D2 = D.array().square();
  const Eigen::MatrixXd J = Eigen::MatrixXd::Identity(m, m) -
                            Eigen::MatrixXd::Constant(m, m, 1.0 / static_cast<double>(m));
  const Eigen::MatrixXd B = -0.5 * J * D2 * J;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (B + B.transpose()));
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(m, dims);
  for (int d = 0; d < dims && d < m; ++d) {
    const Eigen::Index k = m - 1 - d;  // eigenvalues ascend
    const double lambda = eig.eigenvalues()[k];
    if (lambda <= 0) continue;
    Eigen::VectorXd v = eig.eigenvectors().col(k) * std::sqrt(lambda);
    Eigen::Index arg;
    v.cwiseAbs().maxCoeff(&arg);
    if (v[arg] < 0) v = -v;
    X.col(d) = v;
  }
  return X;
}

}  // namespace blendmetric
