// k-means clustering and the paper's clustering accuracy (Eq. 7).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace blendmetric {

struct KMeansOptions {
  int k = 4;
  int restarts = 20;  // best of this many k-means++ starts (lowest inertia)
  int max_iterations = 100;
  unsigned long seed = 1;
};

struct KMeansResult {
  std::vector<int> assignment;  // cluster of each point, 0..k-1
  Eigen::MatrixXd centers;      // k x dims
  double inertia = 0;           // sum of squared distances to the assigned centres
};

// Lloyd's algorithm on the rows of `points` from k-means++ seeds, best of `restarts`.
KMeansResult kmeans(const Eigen::MatrixXd& points, const KMeansOptions& options);

// Eq. 7: 100 * (consistent assignments) / N, where clusters are matched one-to-one to
// categories in the way that maximises the consistent count (Hungarian algorithm on
// the contingency table). Invariant to relabelling either side. Labels are 0-based.
double clustering_accuracy(const std::vector<int>& clusters, const std::vector<int>& categories);

// Maximum-weight perfect assignment on a square matrix: result[row] = column.
std::vector<int> max_weight_assignment(const Eigen::MatrixXd& weight);

}  // namespace blendmetric
