#include "blendmetric/study/adaptive_selection.h"

#include <gtest/gtest.h>

#include <cmath>

namespace blendmetric {
namespace {

TEST(AdaptiveSelection, UncertaintyFollowsEq5OnAHandComputedConfiguration) {
  // Four expressions on a line (one feature): 0, 1, 3, 6. With w = 1, D = |x - y|.
  Eigen::MatrixXd f(4, 1);
  f << 0, 1, 3, 6;
  const std::vector<Triplet> t = {{0, 1, 3}, {1, 0, 2}, {2, 1, 3}};
  const auto u = triplet_uncertainty(Eigen::VectorXd::Ones(1), f, t);
  // (0; 1, 6): D = 1 vs 6: P = 1 / (1 + e^-5); u = 1 - |2P - 1|.
  auto expect_u = [](double da, double dc) {
    const double p = 1 / (1 + std::exp(da - dc));
    return 1 - std::abs(2 * p - 1);
  };
  EXPECT_NEAR(u[0], expect_u(1, 6), 1e-12);
  EXPECT_NEAR(u[1], expect_u(1, 2), 1e-12);  // (1; 0, 3): 1 vs 2
  EXPECT_NEAR(u[2], expect_u(2, 3), 1e-12);  // (3; 1, 6): 2 vs 3
  EXPECT_NEAR(triplet_uncertainty(Eigen::VectorXd::Zero(1), f, t)[0], 1.0, 1e-12)
      << "w = 0 knows nothing";
}

TEST(AdaptiveSelection, PicksByVotesBelowTheFloorThenByPriority) {
  const std::vector<double> priority = {0.1, 0.9, 0.5, 0.8, 0.7};
  std::vector<int> votes = {0, 1, 0, 1, 1};
  // Below the floor (2): the fewest votes first, priority breaking ties.
  EXPECT_EQ(pick_triplets(priority, votes, {}, 2, {2, 20}), (std::vector<int>{2, 0}));
  // All at the floor: by priority.
  votes = {2, 2, 2, 2, 2};
  EXPECT_EQ(pick_triplets(priority, votes, {}, 2, {3, 20}), (std::vector<int>{1, 3, 4}));
  // Seen triplets and those at max_votes are never picked.
  votes = {2, 5, 2, 2, 2};
  const std::vector<char> seen = {0, 0, 0, 1, 0};
  EXPECT_EQ(pick_triplets(priority, votes, seen, 2, {3, 5}), (std::vector<int>{4, 2, 0}));
  EXPECT_EQ(pick_triplets(priority, votes, seen, 2, {9, 5}).size(), 3u)
      << "fewer when too few are left";
}

TEST(AdaptiveSelection, MajorityLabelsDropTiesAndUnvoted) {
  const std::vector<Triplet> t = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}};
  const auto l = majority_labels(t, {3, 1, 0}, {1, 1, 0});
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].r, 1);
  EXPECT_EQ(l[0].votes_a, 3);
}

}  // namespace
}  // namespace blendmetric
