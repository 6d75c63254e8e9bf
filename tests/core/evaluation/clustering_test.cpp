#include "blendmetric/evaluation/clustering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace blendmetric {
namespace {

TEST(KMeans, FindsSeparableClusters) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.1);
  const double centers[4][2] = {{0, 0}, {5, 0}, {0, 5}, {5, 5}};
  Eigen::MatrixXd X(40, 2);
  std::vector<int> truth(40);
  for (int i = 0; i < 40; ++i) {
    truth[i] = i % 4;
    X(i, 0) = centers[i % 4][0] + noise(rng);
    X(i, 1) = centers[i % 4][1] + noise(rng);
  }
  const KMeansResult r = kmeans(X, KMeansOptions{});
  EXPECT_DOUBLE_EQ(clustering_accuracy(r.assignment, truth), 100.0);
  EXPECT_LT(r.inertia, 40 * 4 * 0.1 * 0.1);
  // Seeded: the same result twice.
  EXPECT_EQ(kmeans(X, KMeansOptions{}).assignment, r.assignment);
}

TEST(ClusteringAccuracy, EquationSevenInvariantToRelabelling) {
  const std::vector<int> categories = {0, 0, 0, 1, 1, 1, 2, 2, 3, 3};
  std::vector<int> clusters = {2, 2, 1, 0, 0, 0, 3, 3, 1, 1};  // one face misplaced
  EXPECT_DOUBLE_EQ(clustering_accuracy(clusters, categories), 90.0);
  std::vector<int> perm = {3, 0, 2, 1};
  for (int& c : clusters) c = perm[c];
  EXPECT_DOUBLE_EQ(clustering_accuracy(clusters, categories), 90.0);
  std::swap(perm[0], perm[1]);
  std::vector<int> relabelled_truth = categories;
  for (int& c : relabelled_truth) c = perm[c];
  EXPECT_DOUBLE_EQ(clustering_accuracy(clusters, relabelled_truth), 90.0);
}

TEST(ClusteringAccuracy, HungarianMatchesBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 10);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd w(5, 5);
    for (int i = 0; i < 25; ++i) w(i / 5, i % 5) = std::floor(u(rng));
    std::vector<int> p(5);
    std::iota(p.begin(), p.end(), 0);
    double best = -1;
    do {
      double s = 0;
      for (int i = 0; i < 5; ++i) s += w(i, p[i]);
      best = std::max(best, s);
    } while (std::next_permutation(p.begin(), p.end()));
    const auto m = max_weight_assignment(w);
    double s = 0;
    for (int i = 0; i < 5; ++i) s += w(i, m[i]);
    EXPECT_DOUBLE_EQ(s, best);
  }
}

}  // namespace
}  // namespace blendmetric
