#include "blendmetric/evaluation/clustering.h"

#include <algorithm>
#include <limits>
#include <random>

namespace blendmetric {

KMeansResult kmeans(const Eigen::MatrixXd& X, const KMeansOptions& o) {
  const Eigen::Index n = X.rows();
  const int k = static_cast<int>(std::min<Eigen::Index>(o.k, n));
  std::mt19937_64 rng(o.seed);
  KMeansResult best;
  best.inertia = std::numeric_limits<double>::infinity();
  for (int start = 0; start < std::max(1, o.restarts); ++start) {
    // k-means++ seeding.
    Eigen::MatrixXd C(k, X.cols());
    std::uniform_int_distribution<Eigen::Index> first(0, n - 1);
    C.row(0) = X.row(first(rng));
    Eigen::VectorXd d2 = (X.rowwise() - C.row(0)).rowwise().squaredNorm();
    for (int c = 1; c < k; ++c) {
      const double total = d2.sum();
      Eigen::Index pick = 0;
      if (total > 0) {
        double u = std::uniform_real_distribution<double>(0, total)(rng);
        for (pick = 0; pick < n - 1 && u >= d2[pick]; ++pick) u -= d2[pick];
      }
      C.row(c) = X.row(pick);
      d2 = d2.cwiseMin((X.rowwise() - C.row(c)).rowwise().squaredNorm());
    }
    std::vector<int> assign(static_cast<size_t>(n), -1);
    double inertia = 0;
    for (int it = 0; it < o.max_iterations; ++it) {
      bool changed = false;
      inertia = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::Index c;
        inertia += (C.rowwise() - X.row(i)).rowwise().squaredNorm().minCoeff(&c);
        if (assign[i] != static_cast<int>(c)) {
          assign[i] = static_cast<int>(c);
          changed = true;
        }
      }
      if (!changed) break;
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, X.cols());
      Eigen::VectorXd count = Eigen::VectorXd::Zero(k);
      for (Eigen::Index i = 0; i < n; ++i) {
        sum.row(assign[i]) += X.row(i);
        count[assign[i]] += 1;
      }
      for (int c = 0; c < k; ++c) {
        if (count[c] > 0) C.row(c) = sum.row(c) / count[c];  // an empty cluster keeps its centre
      }
    }
    if (inertia < best.inertia - 1e-12) {
      best.assignment = assign;
      best.centers = C;
      best.inertia = inertia;
    }
  }
  return best;
}

std::vector<int> max_weight_assignment(const Eigen::MatrixXd& weight) {
  // Hungarian algorithm (shortest augmenting paths, O(n^3)) on cost = max - weight.
  const int n = static_cast<int>(weight.rows());
  const double big = weight.size() ? weight.maxCoeff() : 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0), way_cost(n + 1);
  std::vector<int> p(n + 1, 0), way(n + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<bool> used(n + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = (big - weight(i0 - 1, j - 1)) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  std::vector<int> result(n, -1);
  for (int j = 1; j <= n; ++j) {
    if (p[j] > 0) result[p[j] - 1] = j - 1;
  }
  return result;
}

double clustering_accuracy(const std::vector<int>& clusters, const std::vector<int>& categories) {
  if (clusters.empty()) return 0;
  const int kc = *std::max_element(clusters.begin(), clusters.end()) + 1;
  const int kg = *std::max_element(categories.begin(), categories.end()) + 1;
  const int k = std::max(kc, kg);
  Eigen::MatrixXd table = Eigen::MatrixXd::Zero(k, k);
  for (size_t i = 0; i < clusters.size(); ++i) table(clusters[i], categories[i]) += 1;
  const std::vector<int> match = max_weight_assignment(table);
  double consistent = 0;
  for (int c = 0; c < k; ++c) consistent += table(c, match[c]);
  return 100.0 * consistent / static_cast<double>(clusters.size());
}

}  // namespace blendmetric
