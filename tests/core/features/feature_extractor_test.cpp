#include "blendmetric/features/feature_extractor.h"

#include <gtest/gtest.h>

#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

int index_of(const std::string& name) {
  const auto& n = feature_names();
  return static_cast<int>(std::find(n.begin(), n.end(), name) - n.begin());
}

TEST(Features, FiftyFiveNamedAttributeMajor) {
  const auto& n = feature_names();
  ASSERT_EQ(n.size(), 55u);
  const std::vector<std::string> attributes = {"disp_x",   "disp_y",   "disp_z",  "normal_x",
                                               "normal_y", "normal_z", "k_min",   "k_max",
                                               "k_mean",   "k_gauss",  "saliency"};
  const std::vector<std::string> stats = {"mean", "var", "skew", "kurt", "median"};
  for (size_t a = 0; a < attributes.size(); ++a) {
    for (size_t s = 0; s < stats.size(); ++s)
      EXPECT_EQ(n[a * 5 + s], attributes[a] + "." + stats[s]);
  }
}

TEST(Features, NeutralSphereMatchesAnalyticValues) {
  // Sphere rig of radius 1: its unit box has side 2, so after preprocessing the radius
  // is 0.5 and both principal curvatures are 2 (Gaussian 4); normals are radial.
  const Rig rig = testing::sphere_rig(4);
  FeatureExtractor fx(rig);
  const Eigen::VectorXd f = fx.compute(Eigen::VectorXd::Zero(3));
  for (const char* a : {"disp_x", "disp_y", "disp_z"}) {
    EXPECT_EQ(f[index_of(std::string(a) + ".mean")], 0.0);
    EXPECT_EQ(f[index_of(std::string(a) + ".var")], 0.0);
  }
  // Tolerance 5%: the landmarks sit on the sphere's ~1,300 vertices mesh (level 4),
  // where the normal-cycle estimate is within a few percent of 1/R.
  EXPECT_NEAR(f[index_of("k_min.median")], 2.0, 0.1);
  EXPECT_NEAR(f[index_of("k_max.median")], 2.0, 0.1);
  EXPECT_NEAR(f[index_of("k_gauss.median")], 4.0, 0.4);
  double mean_x = 0;
  for (int l : fx.landmarks()) mean_x += rig.neutral.vertices(l, 0);
  mean_x /= static_cast<double>(fx.landmarks().size());
  EXPECT_NEAR(f[index_of("normal_x.mean")], mean_x, 0.02);  // normals of a unit sphere = positions
}

TEST(Features, PerRigNormalisationIsInvariantToScaleAndTranslationOfTheRig) {
  const Rig rig = testing::sphere_rig(3);
  Rig moved = rig;
  moved.neutral.vertices = (rig.neutral.vertices * 3.5).rowwise() + Eigen::RowVector3d(1, -2, 7);
  moved.deltas *= 3.5;
  Eigen::VectorXd w(3);
  w << 0.4, 0.3, 0.2;
  FeatureExtractor a(rig), b(moved);
  EXPECT_EQ(a.landmarks(), b.landmarks());
  const Eigen::VectorXd fa = a.compute(w), fb = b.compute(w);
  for (int j = 0; j < kNumFeatures; ++j) {
    EXPECT_NEAR(fa[j], fb[j], 1e-6 * (1 + std::abs(fa[j]))) << feature_names()[j];
  }
  // The displacement features do change with the weights (they measure deformation).
  const Eigen::VectorXd fc = a.compute(0.5 * w);
  EXPECT_NEAR(fc[index_of("disp_x.mean")], 0.5 * fa[index_of("disp_x.mean")], 1e-12);
}

TEST(Features, PerModelNormalisationUsesEachExpressionsOwnBox) {
  const Rig rig = testing::sphere_rig(3);
  FeatureOptions per_model;
  per_model.per_model_normalization = true;
  FeatureExtractor a(rig), b(rig, per_model);
  Eigen::VectorXd w(3);
  w << 1.0, 0, 0;  // push_x widens the box along x
  const Eigen::VectorXd fa = a.compute(w), fb = b.compute(w);
  EXPECT_NE(fa[index_of("disp_x.mean")], fb[index_of("disp_x.mean")]);
  // At the neutral both agree: the per-rig box is the neutral's own box.
  const Eigen::VectorXd na = a.compute(Eigen::VectorXd::Zero(3)),
                        nb = b.compute(Eigen::VectorXd::Zero(3));
  EXPECT_LT((na - nb).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Features, VerticesOutsideTheFeatureRegionDoNotMatter) {
  Rig rig = testing::sphere_rig(3);
  for (int i = 0; i < rig.num_vertices(); ++i) {
    if (rig.neutral.vertices(i, 2) > -0.5) rig.feature_region.push_back(i);
  }
  Rig moved = rig;
  for (int i = 0; i < rig.num_vertices(); ++i) {
    if (rig.neutral.vertices(i, 2) <= -0.5) moved.neutral.vertices(i, 2) -= 0.3;
  }
  Eigen::VectorXd w(3);
  w << 0.2, 0.3, 0.4;
  FeatureExtractor a(rig), b(moved);
  EXPECT_LT((a.compute(w) - b.compute(w)).cwiseAbs().maxCoeff(), 1e-12);
}

// Threads only schedule the work (the blend's rows, curvature over the landmarks, the
// tensor away from the boundary beside saliency, the saliency sigmas and the maps'
// suppression at once): the features must be the same to the bit. The grid rig has a
// boundary (the cotangent curvature's gap the tensor fills) and with a small
// max_exact_neighbours some sigmas go by cells, so every task kind runs; three threads
// cut the landmarks into three ranges (not a power of two), and two targets at once make
// each blended coordinate a sum of several terms.
TEST(Features, ThreadsGiveBitwiseTheSameFeatures) {
  const Rig rig = testing::grid_rig(40);
  for (int threads : {2, 3}) {
    FeatureOptions one, many;
    one.saliency.max_exact_neighbours = many.saliency.max_exact_neighbours = 24;
    many.threads = threads;
    FeatureExtractor a(rig, one), b(rig, many);
    for (int t = 0; t < rig.num_targets(); ++t) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
      w[t] = 0.7;
      w[(t + 1) % rig.num_targets()] += 0.2;
      const Eigen::VectorXd fa = a.compute(w), fb = b.compute(w);
      ASSERT_GT(a.last_fields().saliency.maxCoeff(), 0);
      for (int j = 0; j < kNumFeatures; ++j) {
        EXPECT_EQ(fa[j], fb[j]) << feature_names()[j] << ", target " << t << ", " << threads
                                << " threads";
      }
    }
    // Some sigmas went by cells, some stayed exact.
    const SaliencyWorkspace& ws = b.analyzer().saliency_workspace();
    EXPECT_GT(ws.num_exact, 0);
    EXPECT_LT(ws.num_exact, static_cast<int>(ws.sigmas.size()));
  }
}

// The features are continuous in the weights, so a distance on any of them is: from a
// mixed expression of the sample face, each target moved in 50 steps of 2e-5, no single
// step carries more than a quarter of a feature's total variation along the way (a jump
// carries nearly all of it). Paths where the old principal curvatures swapped (a tensor
// eigenvector chosen by its angle to the normal) and the old saliency jumped (a vertex
// crossing a hard ball edge, a local maximum born in the suppression) are among these.
TEST(Features, EveryFeatureIsContinuousInTheWeights) {
  const Rig rig = make_sample_face();
  FeatureExtractor fx(rig, {});
  Eigen::VectorXd w0(rig.num_targets());
  w0 << 0.3744, 0.1062, 0.0181, 0.2954, 0.0914;
  for (int k = 0; k < rig.num_targets(); ++k) {
    Eigen::VectorXd w = w0, previous = fx.compute(w);
    Eigen::VectorXd largest = Eigen::VectorXd::Zero(previous.size()), total = largest;
    for (int i = 1; i <= 50; ++i) {
      w[k] = w0[k] + 2e-5 * i;
      const Eigen::VectorXd f = fx.compute(w);
      const Eigen::VectorXd step = (f - previous).cwiseAbs();
      largest = largest.cwiseMax(step);
      total += step;
      previous = f;
    }
    for (Eigen::Index j = 0; j < total.size(); ++j) {
      EXPECT_LE(largest[j], 0.25 * total[j] + 1e-12 * (1 + std::abs(previous[j])))
          << rig.target_names[k] << " " << feature_names()[j];
    }
  }
}

TEST(FeatureRanges, MinMaxToUnitInterval) {
  Eigen::MatrixXd rows(3, 2);
  rows << 1, 5, 3, 5, 2, 5;
  const FeatureRanges r = fit_ranges(rows, {"a", "b"});
  Eigen::MatrixXd n = rows;
  apply_ranges(r, n);
  EXPECT_DOUBLE_EQ(n(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(n(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(n(2, 0), 0.5);
  EXPECT_DOUBLE_EQ(n(1, 1), 0.0);  // constant column
  Eigen::VectorXd fresh(2);
  fresh << 5, 9;
  apply_ranges(r, fresh);
  EXPECT_DOUBLE_EQ(fresh[0], 2.0);  // outside the fitted range, not clamped
}

TEST(IctFaceKit, AllExpressionsGiveFiniteFeatures) {
  const auto ict = testing::ict_facekit_path();
  if (ict.empty())
    GTEST_SKIP()
        << "ICT-FaceKit not found (set BLENDMETRIC_ICT_FACEKIT or place ../shared/ict-facekit)";
  const Rig rig = load_rig(ict);
  FeatureExtractor fx(rig);
  // Landmarks come from the face region only, and a share comparable to the paper's.
  EXPECT_EQ(fx.landmarks().size(), static_cast<size_t>(std::lround(9409 * 382.0 / 2126.0)));
  EXPECT_LE(fx.landmarks().back(), 9408);
  for (int k = 0; k < rig.num_targets(); ++k) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
    w[k] = 1.0;
    const Eigen::VectorXd f = fx.compute(w);
    EXPECT_TRUE(f.allFinite()) << rig.target_names[k];
    EXPECT_GT(f.segment(0, 15).cwiseAbs().maxCoeff(), 0.0) << rig.target_names[k];
  }
}

}  // namespace
}  // namespace blendmetric
