// Pruning on known configurations: clusters on a line, duplicates, brute-force checks.
#include "blendmetric/assistant/expression_pruning.h"

#include <gtest/gtest.h>

#include <cmath>

#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

Eigen::MatrixXd line_distances(const std::vector<double>& x) {
  const Eigen::Index m = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd d(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j)
      d(i, j) = std::abs(x[static_cast<size_t>(i)] - x[static_cast<size_t>(j)]);
  }
  return d;
}

// Three tight clusters (diameter 2) 100 apart, with an exact duplicate in one
// (integers, so every distance is exact).
const std::vector<double> kPoints = {0, 1, 2, 100, 101, 102, 200, 201, 201};

void expect_valid(const Eigen::MatrixXd& d, const PruneSummary& s, double threshold) {
  for (Eigen::Index j = 0; j < d.rows(); ++j) {
    double nearest = INFINITY;
    for (int k : s.kept) nearest = std::min(nearest, d(k, j));
    EXPECT_LE(nearest, threshold) << "expression " << j;
    EXPECT_DOUBLE_EQ(s.distance[static_cast<size_t>(j)], nearest);
  }
}

TEST(ExpressionPruning, ThresholdKeepsOnePerClusterAndCoversEveryRemovedOne) {
  const Eigen::MatrixXd d = line_distances(kPoints);
  const PruneSummary s = prune_by_threshold(d, 2);
  EXPECT_EQ(s.kept.size(), 3u);
  expect_valid(d, s, 2);
  EXPECT_LE(s.covering_radius, 2);
  // At the cluster radius the middles cover the first two clusters; in the third, 200
  // covers its duplicate pair at 1 too and wins the tie by index.
  const PruneSummary mid = prune_by_threshold(d, 1);
  EXPECT_EQ(mid.kept, (std::vector<int>{1, 4, 6}));
  expect_valid(d, mid, 1);
  // Below it, more are needed, and all removed ones are still covered.
  const PruneSummary tight = prune_by_threshold(d, 0.5);
  EXPECT_EQ(tight.kept.size(), 8u);
  expect_valid(d, tight, 0.5);
}

TEST(ExpressionPruning, ZeroThresholdKeepsAllDistinctOnes) {
  const Eigen::MatrixXd d = line_distances(kPoints);
  const PruneSummary s = prune_by_threshold(d, 0.0);
  EXPECT_EQ(s.kept.size(), kPoints.size() - 1);  // 20.1 twice
  expect_valid(d, s, 0.0);
}

TEST(ExpressionPruning, ThresholdSetIsNeverLargerThanNeededOnRandomLines) {
  // Brute force: the smallest covering subset of 10 random points, against greedy
  // within its ln(M) + 1 bound, and validity always.
  unsigned state = 7;
  auto next = [&] { return (state = state * 1103515245u + 12345u) % 1000 / 100.0; };
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> x(10);
    for (double& v : x) v = next();
    const Eigen::MatrixXd d = line_distances(x);
    const double t = 1.0;
    const PruneSummary s = prune_by_threshold(d, t);
    expect_valid(d, s, t);
    int best = 10;
    for (int mask = 1; mask < 1024; ++mask) {
      bool ok = true;
      for (int j = 0; j < 10 && ok; ++j) {
        bool c = false;
        for (int k = 0; k < 10; ++k) c = c || ((mask >> k & 1) && d(k, j) <= t);
        ok = c;
      }
      if (ok) best = std::min(best, __builtin_popcount(static_cast<unsigned>(mask)));
    }
    EXPECT_LE(static_cast<double>(s.kept.size()), best * (1 + std::log(10.0)));
    EXPECT_GE(static_cast<int>(s.kept.size()), best);
  }
}

TEST(ExpressionPruning, BudgetPicksOnePerClusterWithinTwiceTheBestRadius) {
  const Eigen::MatrixXd d = line_distances(kPoints);
  const PruneSummary s = prune_to_budget(d, 3);
  ASSERT_EQ(s.kept.size(), 3u);
  // The best 3-centre radius is 1 (the cluster middles); Gonzalez is within 2x.
  EXPECT_LE(s.covering_radius, 2);
  int per_cluster[3] = {0, 0, 0};
  for (int k : s.kept) ++per_cluster[static_cast<int>(kPoints[static_cast<size_t>(k)] / 100 + 0.5)];
  EXPECT_EQ(per_cluster[0] * per_cluster[1] * per_cluster[2], 1);
  // Keeping all of them keeps distinct indices even with a duplicate.
  const PruneSummary all = prune_to_budget(d, static_cast<int>(kPoints.size()));
  EXPECT_EQ(all.kept.size(), kPoints.size());
  EXPECT_EQ(all.covering_radius, 0.0);
}

TEST(ExpressionPruning, RejectsBadInput) {
  const Eigen::MatrixXd d = line_distances(kPoints);
  EXPECT_THROW(prune_by_threshold(d, -1), InputError);
  EXPECT_THROW(prune_to_budget(d, 0), InputError);
  EXPECT_THROW(prune_to_budget(d, 10), InputError);
  Eigen::MatrixXd bad = d;
  bad(0, 1) = NAN;
  EXPECT_THROW(prune_by_threshold(bad, 1), InputError);
  EXPECT_THROW(prune_by_threshold(Eigen::MatrixXd::Zero(2, 3), 1), InputError);
}

}  // namespace
}  // namespace blendmetric
