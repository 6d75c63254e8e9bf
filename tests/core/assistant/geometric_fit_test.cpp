// The geometric solver against analytic answers: exact recovery inside the constraint
// set, and for orthogonal targets of equal norm (G = c I) the Euclidean projection of
// the unconstrained answer onto the set.
#include "blendmetric/assistant/geometric_fit.h"

#include <gtest/gtest.h>

#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/sample_face.h"
#include "support/analytic_meshes.h"

namespace blendmetric {
namespace {

// Four targets, each lifting its own block of vertices by 1 along z: B^T B = m I.
Rig orthogonal_rig(WeightConstraint c) {
  Rig rig;
  rig.neutral = testing::bump_plane(1.0, 12, 0.0, 0.5);
  rig.constraint = c;
  const Eigen::Index n = rig.neutral.vertices.rows();
  for (int k = 0; k < 4; ++k) {
    Positions t = rig.neutral.vertices;
    for (Eigen::Index i = k * (n / 4); i < (k + 1) * (n / 4); ++i) t(i, 2) += 1.0;
    add_target(rig, "block" + std::to_string(k), t);
  }
  return rig;
}

TEST(GeometricFit, RecoversWeightsInsideTheSimplexExactly) {
  const Rig rig = make_sample_face();
  Eigen::VectorXd w(5);
  w << 0.3, 0.1, 0, 0.25, 0.05;
  const GeometricFitSummary s = fit_geometric(rig, blend(rig, w));
  EXPECT_TRUE(s.converged);
  EXPECT_LT((s.weights - w).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(s.vertex_rms, 1e-8);
}

TEST(GeometricFit, OrthogonalTargetsGiveTheProjectionOntoTheConstraintSet) {
  Eigen::VectorXd outside(4);
  outside << 0.9, 0.6, -0.3, 1.4;  // sum 2.6, one negative, one above 1
  for (const WeightConstraint c : {WeightConstraint::kSimplex, WeightConstraint::kBox}) {
    const Rig rig = orthogonal_rig(c);
    const GeometricFitSummary s = fit_geometric(rig, blend(rig, outside));
    ASSERT_TRUE(s.converged) << to_string(c);
    // Hand-computed. Box: clamp to [0, 1]. Capped simplex: clamp(w - tau, 0, 1) with
    // sum 1; with entries 0.9 and 1.4 left positive, 2.3 - 2 tau = 1 gives tau = 0.65
    // (0.6 - 0.65 < 0 drops out, 1.4 - 0.65 = 0.75 stays below the cap).
    Eigen::VectorXd expected(4);
    if (c == WeightConstraint::kBox) {
      expected << 0.9, 0.6, 0, 1;
    } else {
      expected << 0.25, 0, 0, 0.75;
    }
    EXPECT_LT((s.weights - expected).cwiseAbs().maxCoeff(), 1e-9) << to_string(c);
    EXPECT_NO_THROW(check_weights(rig, s.weights, "fit"));
  }
}

TEST(GeometricFit, SmallQuadraticProgramMatchesItsKktSolution) {
  // min 1/2 w^T G w - c^T w; unconstrained minimiser G^-1 c = (1, 1) violates sum <= 1;
  // on the face sum = 1 the symmetric problem gives (0.5, 0.5).
  Eigen::MatrixXd G(2, 2);
  G << 2, 1, 1, 2;
  const Eigen::VectorXd c = G * Eigen::Vector2d(1, 1);
  int it = 0;
  bool ok = false;
  const Eigen::VectorXd w =
      constrained_least_squares(G, c, WeightConstraint::kSimplex, {}, &it, &ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR(w[0], 0.5, 1e-10);
  EXPECT_NEAR(w[1], 0.5, 1e-10);
  const Eigen::VectorXd b = constrained_least_squares(G, c, WeightConstraint::kBox);
  EXPECT_NEAR(b[0], 1.0, 1e-10);
  EXPECT_NEAR(b[1], 1.0, 1e-10);
}

TEST(GeometricFit, RejectsAnotherVertexCount) {
  const Rig rig = make_sample_face();
  EXPECT_THROW(fit_geometric(rig, Positions::Zero(10, 3)), InputError);
}

}  // namespace
}  // namespace blendmetric
