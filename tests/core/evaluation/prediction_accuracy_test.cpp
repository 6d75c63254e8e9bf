#include "blendmetric/evaluation/prediction_accuracy.h"

#include <gtest/gtest.h>

#include <set>

#include "blendmetric/metric/baseline_distances.h"

namespace blendmetric {
namespace {

TEST(PredictionAccuracy, CountsAgreementAndHalfTies) {
  Eigen::MatrixXd D(3, 3);
  D << 0, 1, 2,  //
      1, 0, 1,   //
      2, 1, 0;
  std::vector<LabeledTriplet> labels = {
      {0, 1, 2, 1, 3, 0},  // D(0,1)=1 < D(0,2)=2 and r = 1: correct
      {0, 1, 2, 0, 0, 3},  // wrong
      {1, 0, 2, 1, 2, 1},  // tie: half
  };
  EXPECT_DOUBLE_EQ(prediction_accuracy(D, labels), 1.5 / 3);
  EXPECT_DOUBLE_EQ(prediction_accuracy(D, labels, {0}), 1.0);
}

TEST(Splits, SeededDisjointAndComplete) {
  const Split s = random_split(100, 0.7, 42);
  EXPECT_EQ(s.train.size(), 70u);
  EXPECT_EQ(s.test.size(), 30u);
  std::set<int> all(s.train.begin(), s.train.end());
  all.insert(s.test.begin(), s.test.end());
  EXPECT_EQ(all.size(), 100u);
  EXPECT_EQ(random_split(100, 0.7, 42).test, s.test);
  EXPECT_NE(random_split(100, 0.7, 43).test, s.test);
  const auto folds = k_folds(s.train, 5, 1);
  std::multiset<int> tested;
  for (const auto& f : folds) {
    EXPECT_EQ(f.test.size(), 14u);
    EXPECT_EQ(f.train.size(), 56u);
    tested.insert(f.test.begin(), f.test.end());
  }
  EXPECT_EQ(tested, std::multiset<int>(s.train.begin(), s.train.end()));
}

TEST(Interval, StudentTHalfWidth) {
  // {1,2,3,4,5}: mean 3, sd sqrt(2.5), t(0.975, 4) = 2.776.
  const Interval i = mean_interval95({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(i.mean, 3.0);
  EXPECT_NEAR(i.half_width, 2.776 * std::sqrt(2.5) / std::sqrt(5.0), 1e-12);
}

TEST(BaselineDistances, DominantTargetUsesTheReferencesLargestWeight) {
  Eigen::MatrixXd p(3, 3);
  p << 0, 0.8, 0.1,  // reference: angry-dominant
      0.9, 0.7, 0,   // close in angry
      0, 0.2, 0.1;   // far in angry
  const Eigen::MatrixXd d = dominant_target_distance_matrix(p);
  EXPECT_NEAR(d(0, 1), 0.1, 1e-15);
  EXPECT_NEAR(d(0, 2), 0.6, 1e-15);
  EXPECT_NEAR(d(1, 0), 0.9, 1e-15);  // reference 1 is dominated by its first weight
  const Eigen::MatrixXd e = parametric_distance_matrix(p);
  EXPECT_NEAR(e(0, 1), std::sqrt(0.81 + 0.01 + 0.01), 1e-15);
  Eigen::VectorXd w(3);
  w << 0, 1, 0;
  EXPECT_NEAR(weighted_feature_distance_matrix(p, w)(0, 2), 0.6, 1e-15);
}

}  // namespace
}  // namespace blendmetric
