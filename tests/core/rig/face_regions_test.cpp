// Face regions from ARKit names (ICT's and Apple's spellings), from motion, and the
// sample face's own regions.
#include "blendmetric/rig/face_regions.h"

#include <gtest/gtest.h>

#include "blendmetric/rig/sample_face.h"

namespace blendmetric {
namespace {

int group(const char* name) {
  const auto& g = region_group_names();
  return static_cast<int>(std::find(g.begin(), g.end(), name) - g.begin());
}

TEST(FaceRegions, ArkitNamesInBothSpellingsFindTheirGroup) {
  EXPECT_EQ(arkit_region_group("browDown_L"), group("brow"));
  EXPECT_EQ(arkit_region_group("browInnerUp"), group("brow"));
  EXPECT_EQ(arkit_region_group("eyeBlinkLeft"), group("eye"));
  EXPECT_EQ(arkit_region_group("eyeBlink_R"), group("eye"));
  EXPECT_EQ(arkit_region_group("cheekSquint_L"), group("cheek"));
  EXPECT_EQ(arkit_region_group("noseSneerRight"), group("nose"));
  EXPECT_EQ(arkit_region_group("jawOpen"), group("jaw"));
  EXPECT_EQ(arkit_region_group("mouthSmileLeft"), group("mouth"));
  // Not a group: other words that share a prefix, and names outside the vocabulary.
  EXPECT_EQ(arkit_region_group("eyes"), -1);
  EXPECT_EQ(arkit_region_group("eyebrowRaise"), -1);
  EXPECT_EQ(arkit_region_group("PupilDilate_L"), -1);
  EXPECT_EQ(arkit_region_group("tongueOut"), -1);
  EXPECT_EQ(arkit_region_group("happy"), -1);
  EXPECT_EQ(arkit_region_group("mouth"), -1);
}

TEST(FaceRegions, EachVertexGoesToTheGroupThatMovesItMost) {
  // Five vertices; group 0 moves vertices 0 and 1, group 1 moves 1 more and 2; vertex 3
  // moves by less than 5% of the large motions, vertex 4 is outside the vertex list.
  const int n = 5;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(3 * n), b = Eigen::VectorXd::Zero(3 * n);
  a[0] = 1.0;       // vertex 0 by 1
  a[3 + 1] = 0.5;   // vertex 1 by 0.5
  b[3 + 2] = -0.8;  // vertex 1 by 0.8 (more than group 0)
  b[6] = 1.0;       // vertex 2 by 1
  b[9] = 0.01;      // vertex 3 by 0.01: below the threshold
  b[12] = 1.0;      // vertex 4: not in the list
  Eigen::MatrixXd fields(3 * n, 3);
  fields << a, b, Eigen::VectorXd::Constant(3 * n, 5.0);  // the third column is skipped
  const std::vector<int> r = regions_from_motion(fields, {0, 1, -1}, {0, 1, 2, 3}, n);
  EXPECT_EQ(r, (std::vector<int>{0, 1, 1, -1, -1}));
}

TEST(FaceRegions, TheSampleFaceHasItsOwnRegionsOnBothSides) {
  const Rig rig = make_sample_face();
  const FaceRegions r = face_regions(rig);
  EXPECT_EQ(r.source, "rig");
  for (const char* g : {"brow", "eye", "cheek", "jaw", "mouth"}) {
    int side[2] = {0, 0};
    for (int v = 0; v < rig.num_vertices(); ++v) {
      if (r.group[static_cast<size_t>(v)] == group(g)) ++side[r.side[static_cast<size_t>(v)]];
    }
    EXPECT_GE(side[0], 10) << g;
    // The face is symmetric: each half holds about as many region vertices.
    EXPECT_NEAR(side[0], side[1], 0.1 * (side[0] + side[1]) + 2) << g;
  }
  // Brows lie above the mouth.
  double brow_y = 0, mouth_y = 0;
  int nb = 0, nm = 0;
  for (int v = 0; v < rig.num_vertices(); ++v) {
    const int g = r.group[static_cast<size_t>(v)];
    if (g == group("brow")) brow_y += rig.neutral.vertices(v, 1), ++nb;
    if (g == group("mouth")) mouth_y += rig.neutral.vertices(v, 1), ++nm;
  }
  EXPECT_GT(brow_y / nb, mouth_y / nm);
}

TEST(FaceRegions, ARigWithoutNamesOrRegionsHasNone) {
  Rig rig = make_sample_face();
  rig.regions.clear();
  const FaceRegions r = face_regions(rig);
  EXPECT_EQ(r.source, "none");
  for (int g : r.group) EXPECT_EQ(g, -1);
}

}  // namespace
}  // namespace blendmetric
