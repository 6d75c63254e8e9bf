#include "blendmetric/judgments/triplet_credit.h"

#include <gtest/gtest.h>

namespace blendmetric {
namespace {

TEST(TripletCredit, OneForTheMajoritysCandidateZeroForTheOtherHalfOnATie) {
  const LabeledTriplet chose_a{0, 1, 2, 1, 3, 0}, chose_c{0, 1, 2, 0, 0, 3};
  EXPECT_EQ(triplet_credit(chose_a, 1.0, 2.0), 1.0);
  EXPECT_EQ(triplet_credit(chose_a, 2.0, 1.0), 0.0);
  EXPECT_EQ(triplet_credit(chose_c, 2.0, 1.0), 1.0);
  EXPECT_EQ(triplet_credit(chose_c, 1.0, 2.0), 0.0);
  EXPECT_EQ(triplet_credit(chose_a, 1.5, 1.5), 0.5);
  EXPECT_EQ(triplet_credit(chose_c, 0.0, 0.0), 0.5);
}

}  // namespace
}  // namespace blendmetric
