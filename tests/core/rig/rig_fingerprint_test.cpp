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

// The mesh's identity: its topology and feature region, not its shape or targets.
TEST(MeshFingerprint, MatchesFnv1aOfTheSpecifiedBytesAndIgnoresTheShape) {
  // Three vertices, one triangle (0, 1, 2), no feature region (so all three): the hashed
  // words are 3 (vertices), 1 (triangles), 0, 1, 2, 3 (region size), 0, 1, 2. FNV-1a 64
  // of those bytes, computed with an independent Python implementation, is
  // ad655473255111e4.
  Rig tri;
  tri.neutral.vertices = Positions::Zero(3, 3);
  tri.neutral.triangles.resize(1, 3);
  tri.neutral.triangles << 0, 1, 2;
  EXPECT_EQ(mesh_fingerprint(tri), "ad655473255111e4");
  Rig moved = tri;
  moved.neutral.vertices(1, 0) = 0.5;
  moved.target_names = {"a"};
  moved.deltas = Eigen::MatrixXd::Ones(9, 1);
  EXPECT_EQ(mesh_fingerprint(moved), "ad655473255111e4");
  EXPECT_NE(rig_fingerprint(moved), rig_fingerprint(tri));
  Rig flipped = tri;
  flipped.neutral.triangles << 0, 2, 1;
  EXPECT_NE(mesh_fingerprint(flipped), mesh_fingerprint(tri));
  Rig region = tri;
  region.feature_region = {0, 1};
  EXPECT_NE(mesh_fingerprint(region), mesh_fingerprint(tri));

  const Rig sphere = testing::sphere_rig(2);
  EXPECT_EQ(mesh_fingerprint(testing::sphere_rig(2)), mesh_fingerprint(sphere));
  EXPECT_NE(mesh_fingerprint(testing::subdivided_rig(sphere)), mesh_fingerprint(sphere));
}

}  // namespace
}  // namespace blendmetric
