#include "blendmetric/rig/rig_fingerprint.h"

#include <gtest/gtest.h>

#include "support/test_rigs.h"

namespace blendmetric {
namespace {

TEST(RigFingerprint, MatchesFnv1aOfTheSpecifiedBytes) {
  // One vertex at (0.5, -0.25, 1.0000004), one target "ab". The hashed bytes, as
  // little-endian 64-bit words: 1 (vertices), 1 (targets), 2 (name length), 'a' 'b',
  // 500000, -250000, 1000000 (coordinates x 1e6, rounded). FNV-1a 64 of those bytes,
  // computed with an independent Python implementation, is bb694834772685f5.
  Rig rig;
  rig.neutral.vertices.resize(1, 3);
  rig.neutral.vertices << 0.5, -0.25, 1.0000004;
  rig.target_names = {"ab"};
  rig.deltas = Eigen::MatrixXd::Zero(3, 1);
  EXPECT_EQ(rig_fingerprint(rig), "bb694834772685f5");
}

TEST(RigFingerprint, ChangesWithIdentityNotWithRoundOff) {
  const Rig rig = testing::sphere_rig(2);
  const std::string base = rig_fingerprint(rig);
  ASSERT_EQ(base.size(), 16u);
  EXPECT_EQ(base.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(rig_fingerprint(testing::sphere_rig(2)), base);

  Rig moved = rig;
  moved.neutral.vertices(5, 1) += 1e-3;
  EXPECT_NE(rig_fingerprint(moved), base);
  Rig renamed = rig;
  renamed.target_names[1] = "pull_z";
  EXPECT_NE(rig_fingerprint(renamed), base);
  Rig fewer = rig;
  fewer.target_names.pop_back();
  fewer.deltas.conservativeResize(Eigen::NoChange, 2);
  EXPECT_NE(rig_fingerprint(fewer), base);
  EXPECT_NE(rig_fingerprint(testing::sphere_rig(3)), base);
  // Rounding noise far below the 1e-6 quantum, e.g. from re-saving an OBJ.
  Rig noisy = rig;
  noisy.neutral.vertices(7, 0) += 1e-12;
  EXPECT_EQ(rig_fingerprint(noisy), base);
}

}  // namespace
}  // namespace blendmetric
