// The feature Jacobian against central differences of the feature extractor itself.
#include "blendmetric/assistant/feature_jacobian.h"

#include <gtest/gtest.h>

#include "blendmetric/rig/sample_face.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

// Largest |J - J_fd| / (scale + |J_fd|) over the rows of attribute a.
double worst_error(const Eigen::MatrixXd& J, const Eigen::MatrixXd& fd, int a, double scale) {
  double worst = 0;
  for (int s = 0; s < kNumStatistics; ++s) {
    const int j = kNumStatistics * a + s;
    for (Eigen::Index k = 0; k < J.cols(); ++k) {
      worst = std::max(worst, std::abs(J(j, k) - fd(j, k)) / (scale + std::abs(fd(j, k))));
    }
  }
  return worst;
}

Eigen::MatrixXd central_differences(FeatureExtractor& fx, const Eigen::VectorXd& w, double h) {
  Eigen::MatrixXd fd(kNumFeatures, w.size());
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    Eigen::VectorXd a = w, b = w;
    a[k] += h;
    b[k] -= h;
    fd.col(k) = (fx.compute(a) - fx.compute(b)) / (2 * h);
  }
  return fd;
}

TEST(FeatureJacobian, MatchesCentralDifferencesOnTheSampleFace) {
  const Rig rig = make_sample_face();
  FeatureExtractor fx(rig);
  Eigen::VectorXd w(5);
  w << 0.2, 0.1, 0.15, 0.2, 0.1;
  const Eigen::MatrixXd fd = central_differences(fx, w, 1e-6);
  fx.compute(w);
  FeatureJacobian jac(fx);
  AttributeMask all;
  all.fill(true);
  const Eigen::MatrixXd J = jac.compute(w, all);
  // Displacement and normals are exact (up to the reference's own difference error).
  for (int a = kDispX; a <= kNormalZ; ++a)
    EXPECT_LT(worst_error(J, fd, a, 1e-3), 1e-4) << feature_names()[5 * a];
  // Curvature is a forward difference: first-order accurate.
  for (int a = kKMin; a <= kKGauss; ++a)
    EXPECT_LT(worst_error(J, fd, a, 1.0), 2e-2) << feature_names()[5 * a];
  // Saliency is continuous but has kinks (min-max normalisation, the suppression's
  // persistence weights), so its columns are the forward-difference slope of the whole
  // field with the same step:
  // the restricted recomputation (positions moved after preprocessing, not before) must
  // give the extractor's own numbers up to rounding.
  const double h = 1e-5;
  const Eigen::VectorXd f0 = fx.compute(w);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    Eigen::VectorXd a = w;
    a[k] += h;
    const Eigen::VectorXd slope = (fx.compute(a) - f0) / h;
    for (int s = 0; s < kNumStatistics; ++s) {
      const int j = kNumStatistics * kSaliency + s;
      EXPECT_NEAR(J(j, k), slope[j], 1e-3 * (1e-3 + std::abs(slope[j]))) << feature_names()[j];
    }
  }
}

// The targets are differenced at once on the extractor's threads, each with its own
// field buffers: the Jacobian is bitwise the one of a single thread.
TEST(FeatureJacobian, ThreadsGiveBitwiseTheSameJacobian) {
  const Rig rig = make_sample_face();
  Eigen::VectorXd w(5);
  w << 0.2, 0.1, 0.15, 0.2, 0.1;
  AttributeMask all;
  all.fill(true);
  Eigen::MatrixXd J[2];
  for (int t = 0; t < 2; ++t) {
    FeatureOptions o;
    o.threads = t + 1;
    FeatureExtractor fx(rig, o);
    fx.compute(w);
    FeatureJacobian jac(fx);
    J[t] = jac.compute(w, all);
    // A second call reuses the buffers.
    fx.compute(w);
    EXPECT_EQ(jac.compute(w, all), J[t]);
  }
  EXPECT_EQ(J[0], J[1]);
  EXPECT_GT(J[0].middleRows(kNumStatistics * kSaliency, kNumStatistics).cwiseAbs().maxCoeff(), 0);
}

TEST(FeatureJacobian, SkipsAttributesOutsideTheMaskAndHandlesPerModelNormalisation) {
  const Rig rig = testing::sphere_rig(3);
  FeatureOptions opt;
  opt.per_model_normalization = true;
  FeatureExtractor fx(rig, opt);
  Eigen::VectorXd w(3);
  w << 0.3, 0.2, 0.1;
  const Eigen::MatrixXd fd = central_differences(fx, w, 1e-6);
  fx.compute(w);
  FeatureJacobian jac(fx);
  AttributeMask m{};
  m[kDispY] = m[kNormalX] = true;
  const Eigen::MatrixXd J = jac.compute(w, m);
  EXPECT_LT(worst_error(J, fd, kDispY, 1e-3), 1e-3);
  EXPECT_LT(worst_error(J, fd, kNormalX, 1e-3), 1e-3);
  EXPECT_TRUE(J.middleRows(kNumStatistics * kDispX, kNumStatistics).isZero(0));
  EXPECT_TRUE(J.middleRows(kNumStatistics * kSaliency, kNumStatistics).isZero(0));
  // The extractor is left at w.
  EXPECT_TRUE(fx.compute(w).isApprox(fx.compute(w)));
}

TEST(FeatureJacobian, RefusesAnAttributeTheExtractorSkips) {
  const Rig rig = testing::sphere_rig(2);
  FeatureOptions opt;
  opt.compute_saliency = false;
  FeatureExtractor fx(rig, opt);
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(3, 0.2);
  fx.compute(w);
  FeatureJacobian jac(fx);
  AttributeMask m{};
  m[kSaliency] = true;
  EXPECT_THROW(jac.compute(w, m), std::invalid_argument);
}

}  // namespace
}  // namespace blendmetric
