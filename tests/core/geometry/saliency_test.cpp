#include "blendmetric/geometry/saliency.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "blendmetric/geometry/topology.h"
#include "support/analytic_meshes.h"

namespace blendmetric {
namespace {

// Exact mean curvature of the height field z = h exp(-(x^2 + y^2) / (2 w^2)) at each
// vertex's (x, y): H = ((1 + hy^2) hxx - 2 hx hy hxy + (1 + hx^2) hyy) / (2 (1 + |grad|^2)^1.5).
Eigen::VectorXd bump_mean_curvature(const Positions& V, double height, double width) {
  Eigen::VectorXd H(V.rows());
  const double w2 = width * width, w4 = w2 * w2;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double x = V(i, 0), y = V(i, 1);
    const double h = height * std::exp(-(x * x + y * y) / (2 * w2));
    const double hx = -x / w2 * h, hy = -y / w2 * h;
    const double hxx = (x * x / w4 - 1 / w2) * h, hyy = (y * y / w4 - 1 / w2) * h;
    const double hxy = x * y / w4 * h;
    H[i] = ((1 + hy * hy) * hxx - 2 * hx * hy * hxy + (1 + hx * hx) * hyy) /
           (2 * std::pow(1 + hx * hx + hy * hy, 1.5));
  }
  return H;
}

// An arbitrary smooth, non-symmetric field (stands in for curvature where only the
// algorithm's handling of a field matters).
Eigen::VectorXd smooth_field(const Positions& V) {
  Eigen::VectorXd c(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    c[i] = 1 + 0.5 * std::sin(3 * V(i, 0) + 1) * std::cos(2 * V(i, 1) + 0.5) + 0.2 * V(i, 2);
  }
  return c;
}

double bbox_epsilon(const Positions& V) {
  return 0.003 * (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

// O(N^2) reference of the centre-surround maps, straight from Lee et al. Eq. 3 with the
// Gaussian lowered by its value at the ball's edge (saliency.h), a non-finite C(x) left
// out of the sums (G = 0 when nothing is left).
Eigen::MatrixXd brute_force_centre_surround(const Positions& V, const Eigen::VectorXd& C,
                                            double epsilon, const std::vector<double>& scales) {
  const Eigen::Index n = V.rows();
  auto gaussian = [&](Eigen::Index v, double sigma) {
    double num = 0, den = 0;
    for (Eigen::Index x = 0; x < n; ++x) {
      const double d2 = (V.row(x) - V.row(v)).squaredNorm();
      if (d2 >= 4 * sigma * sigma || !std::isfinite(C[x])) continue;  // |x - v| < 2 sigma
      const double w = std::exp(-d2 / (2 * sigma * sigma)) - std::exp(-2.0);
      num += w * C[x];
      den += w;
    }
    return den > 0 ? num / den : 0.0;
  };
  Eigen::MatrixXd maps(n, static_cast<Eigen::Index>(scales.size()));
  for (Eigen::Index v = 0; v < n; ++v) {
    for (size_t i = 0; i < scales.size(); ++i) {
      const double sigma = scales[i] * epsilon;
      maps(v, static_cast<Eigen::Index>(i)) = std::abs(gaussian(v, sigma) - gaussian(v, 2 * sigma));
    }
  }
  return maps;
}

// Reference suppression for maps without ties: normalise to [0, 1]; each local maximum's
// persistence by the textbook union-find sweep (vertices from the highest down, a vertex
// joins its higher neighbours' components, and where two meet the one with the lower
// peak dies: its persistence is its peak minus this level; a component alive at the end
// has its peak minus 0); every maximum but the global one weighs min(1, p / prominence).
double brute_force_suppress(const Triangles& F, Eigen::VectorXd& s,
                            double prominence = SaliencyOptions{}.suppression_prominence) {
  const Eigen::Index n = s.size();
  std::vector<std::vector<int>> ring(static_cast<size_t>(n));
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      ring[F(t, k)].push_back(F(t, (k + 1) % 3));
      ring[F(t, (k + 1) % 3)].push_back(F(t, k));
    }
  }
  const double lo = s.minCoeff(), hi = s.maxCoeff();
  if (!(hi > lo)) {
    s.setZero();
    return 0;
  }
  s = (s.array() - lo) / (hi - lo);
  Eigen::Index global;
  s.maxCoeff(&global);
  std::vector<int> order(static_cast<size_t>(n));
  for (Eigen::Index v = 0; v < n; ++v) order[v] = static_cast<int>(v);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return s[a] > s[b]; });
  std::vector<int> parent(static_cast<size_t>(n), -1), peak(static_cast<size_t>(n), -1);
  std::vector<double> persistence(static_cast<size_t>(n), -1);
  std::function<int(int)> find = [&](int v) {
    return parent[v] == v ? v : parent[v] = find(parent[v]);
  };
  for (const int u : order) {
    if (ring[u].empty()) continue;
    parent[u] = u;
    peak[u] = u;
    for (const int w : ring[u]) {
      if (parent[w] < 0) continue;  // not yet swept (lower)
      const int a = find(u), b = find(w);
      if (a == b) continue;
      const int young = s[peak[a]] < s[peak[b]] ? a : b, old = young == a ? b : a;
      persistence[peak[young]] = s[peak[young]] - s[u];
      parent[young] = old;
    }
  }
  double sum = 0, count = 0;
  for (Eigen::Index v = 0; v < n; ++v) {
    if (ring[v].empty() || v == global || !(s[v] > 0)) continue;
    if (parent[v] >= 0 && find(static_cast<int>(v)) == v && peak[v] == v) persistence[v] = s[v];
    if (!(persistence[v] > 0)) continue;  // no local maximum
    const double mu = std::min(1.0, persistence[v] / prominence);
    sum += mu * s[v];
    count += mu;
  }
  const double m = sum / std::max(1.0, count);
  s *= (1 - m) * (1 - m);
  return (1 - m) * (1 - m);
}

// Smooth field plus a narrow Gaussian spot (width 0.03) and a narrow ridge (0.02): features
// of a few edge lengths on the dense meshes below, as curvature has.
Eigen::VectorXd feature_field(const Positions& V) {
  Eigen::VectorXd c = smooth_field(V);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double x = V(i, 0), y = V(i, 1);
    c[i] += 2 * std::exp(-((x - 0.3) * (x - 0.3) + (y + 0.2) * (y + 0.2)) / (2 * 0.03 * 0.03)) +
            std::exp(-(x + 0.4 * y - 0.2) * (x + 0.4 * y - 0.2) / (2 * 0.02 * 0.02));
  }
  return c;
}

double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
  return x.dot(y) / std::sqrt(x.squaredNorm() * y.squaredNorm());
}

// The rows of V in a random order (faces are not needed for the centre-surround maps):
// the fast version's cells and its "lower index visits the pair" rule must not depend
// on the order of the vertices.
Positions shuffled(const Positions& V, std::vector<int>& order) {
  order.resize(static_cast<size_t>(V.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(7);
  std::shuffle(order.begin(), order.end(), rng);
  Positions P(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) P.row(i) = V.row(order[i]);
  return P;
}

TEST(Saliency, DefaultEpsilonIsFractionOfBoundingBoxDiagonal) {
  const Mesh m = testing::bump_plane(1.0, 11, 0.3, 0.25);
  // Box [-1, 1]^2 x [z(corner), z(apex)], z(corner) = 0.3 exp(-2 / (2 0.25^2)).
  const double dz = 0.3 - 0.3 * std::exp(-16.0);
  EXPECT_NEAR(saliency_epsilon(m.vertices), 0.003 * std::sqrt(8 + dz * dz), 1e-15);
  EXPECT_EQ(saliency_epsilon(Positions(0, 3)), 0.0);
}

// (1) Constant mean curvature: every Gaussian average equals the constant, so every
// centre-surround difference vanishes, and the saliency is 0 (not normalised noise).
TEST(Saliency, SphereWithConstantCurvatureHasNoCentreSurroundContrast) {
  const double R = 2.5;
  const Mesh m = testing::icosphere(R, 4);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const Eigen::VectorXd C = Eigen::VectorXd::Constant(m.num_vertices(), 1 / R);
  SaliencyWorkspace ws;
  Eigen::MatrixXd maps;
  centre_surround_maps(m.vertices, C, SaliencyOptions{}, maps, &ws);
  ASSERT_EQ(maps.rows(), m.num_vertices());
  ASSERT_EQ(maps.cols(), 5);
  EXPECT_LE(maps.maxCoeff(), 1e-12 / R);
  EXPECT_GE(maps.minCoeff(), 0.0);
  // The averages themselves (before differencing) are the constant to round-off.
  EXPECT_EQ(ws.gaussian.rows(), 8);  // distinct sigmas {2,3,4,5,6,8,10,12} epsilon
  EXPECT_LE((ws.gaussian.array() - 1 / R).abs().maxCoeff(), 1e-13 / R);

  Eigen::VectorXd s;
  mesh_saliency(m.vertices, topo, C, SaliencyOptions{}, s, &ws);
  ASSERT_EQ(s.size(), m.num_vertices());
  EXPECT_TRUE(s.allFinite());
  EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0);
}

// (2) A Gaussian bump on a plane: the curvature varies only on the bump (|H| = h / w^2 at
// the apex, < 2% of that beyond r = 4w), so the saliency peaks there.
TEST(Saliency, PeaksOnABumpAndIsLowOnTheFlatFarField) {
  const double height = 0.3, width = 0.2;
  const Mesh m = testing::bump_plane(1.0, 61, height, width);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const Eigen::VectorXd H = bump_mean_curvature(m.vertices, height, width);
  Eigen::VectorXd s;
  mesh_saliency(m.vertices, topo, H, SaliencyOptions{}, s);
  ASSERT_TRUE(s.allFinite());
  Eigen::Index argmax;
  const double top = s.maxCoeff(&argmax);
  ASSERT_GT(top, 0.0);
  EXPECT_LE(std::hypot(m.vertices(argmax, 0), m.vertices(argmax, 1)), width);
  double far = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (std::hypot(m.vertices(i, 0), m.vertices(i, 1)) > 4 * width) far = std::max(far, s[i]);
  }
  EXPECT_LT(far, 0.1 * top);
  EXPECT_GE(s.minCoeff(), 0.0);
}

// (3) Saliency depends only on shape: scaling by s (curvature by 1 / s), rotating and
// translating leave it unchanged. The default epsilon follows the axis-aligned bounding
// box, so with it the rotation must map the box to itself (here a quarter turn); with
// epsilon given (and scaled by s) any rotation works.
TEST(Saliency, InvariantUnderUniformScalingAndRigidMotion) {
  const Mesh m = testing::torus(1.0, 0.35, 96, 32);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const Eigen::VectorXd C = smooth_field(m.vertices);
  const double scale = 3.7;
  const Eigen::RowVector3d shift(5.0, -2.0, 0.75);

  SaliencyOptions options;
  Eigen::VectorXd reference, moved;
  mesh_saliency(m.vertices, topo, C, options, reference);
  ASSERT_GT(reference.maxCoeff(), 0.0);
  const double tol = 1e-9 * reference.maxCoeff();

  // Quarter turn about z (x, y, z) -> (-y, x, z): the box's diagonal is unchanged.
  Eigen::Matrix3d quarter;
  quarter << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  Positions P = (scale * m.vertices * quarter.transpose()).rowwise() + shift;
  mesh_saliency(P, topo, C / scale, options, moved);
  EXPECT_LE((moved - reference).cwiseAbs().maxCoeff(), tol);

  // A general rotation with epsilon fixed to the original's (times s).
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  options.epsilon = bbox_epsilon(m.vertices);
  mesh_saliency(m.vertices, topo, C, options, reference);
  P = (scale * m.vertices * rotation.transpose()).rowwise() + shift;
  options.epsilon *= scale;
  mesh_saliency(P, topo, C / scale, options, moved);
  EXPECT_LE((moved - reference).cwiseAbs().maxCoeff(), tol);

  // Without suppression the saliency is a sum of curvature differences: it scales as 1/s.
  options.nonlinear_suppression = false;
  mesh_saliency(P, topo, C / scale, options, moved);
  options.epsilon /= scale;
  mesh_saliency(m.vertices, topo, C, options, reference);
  EXPECT_LE((scale * moved - reference).cwiseAbs().maxCoeff(), 1e-9 * reference.maxCoeff());
}

// (4) The grid-based one-pass version agrees with the O(N^2) definition: vertices in a
// random order, several epsilons (balls from ~1 to ~100 vertices) and non-integer scales.
TEST(Saliency, CentreSurroundMatchesBruteForce) {
  const double height = 0.3, width = 0.25;
  const Mesh m = testing::bump_plane(1.0, 25, height, width);
  std::vector<int> order;
  const Positions V = shuffled(m.vertices, order);
  Eigen::VectorXd H = bump_mean_curvature(V, height, width);
  const double tol = 2e-10 * H.cwiseAbs().maxCoeff();  // 1e-10 max|C| is flushed to 0
  Eigen::VectorXd with_missing = H;  // every 7th value in and around the bump is NaN
  for (Eigen::Index i = 0; i < H.size(); i += 7) {
    if (V.row(i).head<2>().norm() < 0.6) with_missing[i] = std::numeric_limits<double>::quiet_NaN();
  }
  for (const double epsilon : {0.0, 0.004, 0.02}) {
    for (const std::vector<double>& scales :
         {std::vector<double>{2, 3, 4, 5, 6}, std::vector<double>{1.5, 2.5, 7}}) {
      SaliencyOptions options;
      options.epsilon = epsilon;
      options.scales = scales;
      for (const Eigen::VectorXd* C : {&H, &with_missing}) {
        Eigen::MatrixXd fast;
        centre_surround_maps(V, *C, options, fast);
        const Eigen::MatrixXd slow =
            brute_force_centre_surround(V, *C, epsilon > 0 ? epsilon : bbox_epsilon(V), scales);
        ASSERT_EQ(fast.rows(), slow.rows());
        ASSERT_EQ(fast.cols(), slow.cols());
        EXPECT_GT(slow.maxCoeff(), 1e3 * tol);  // the comparison is not between zeros
        EXPECT_LE((fast - slow).cwiseAbs().maxCoeff(), tol)
            << "epsilon " << epsilon << (C == &H ? "" : ", with missing values");
      }
    }
  }
}

// ... and so does the whole pipeline on a closed mesh with a field without ties.
TEST(Saliency, MatchesBruteForceEndToEnd) {
  const Mesh m = testing::torus(1.0, 0.4, 40, 16);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const Eigen::VectorXd C = smooth_field(m.vertices);
  SaliencyOptions options;
  options.epsilon = 0.02;
  Eigen::VectorXd fast;
  SaliencyWorkspace ws;
  mesh_saliency(m.vertices, topo, C, options, fast, &ws);
  Eigen::MatrixXd maps = brute_force_centre_surround(m.vertices, C, 0.02, options.scales);
  Eigen::VectorXd slow = Eigen::VectorXd::Zero(m.num_vertices());
  for (Eigen::Index i = 0; i < maps.cols(); ++i) {
    Eigen::VectorXd s = maps.col(i);
    const double weight = brute_force_suppress(m.triangles, s);
    EXPECT_NEAR(ws.scale_weights[static_cast<size_t>(i)], weight, 1e-8) << "scale " << i;
    EXPECT_LE((ws.scale_maps.col(i) - s).cwiseAbs().maxCoeff(), 1e-8) << "scale " << i;
    slow += s;
  }
  EXPECT_GT(slow.maxCoeff(), 0.1);
  EXPECT_LE((fast - slow).cwiseAbs().maxCoeff(), 1e-8);
}

// (5) Lee's suppression on hand-made maps over a 41 x 41 grid, peaks of width one spacing
// at least 10 spacings apart (the tails between them are below 1e-5).
class Suppression : public ::testing::Test {
 protected:
  void SetUp() override {
    grid_ = testing::bump_plane(1.0, 41, 0.0, 1.0);
    topo_ = build_topology(grid_.triangles, grid_.num_vertices());
  }
  // Sum of Gaussian peaks (grid column, row, height) of width one spacing.
  Eigen::VectorXd peaks(const std::vector<std::array<double, 3>>& list) const {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(grid_.num_vertices());
    for (int v = 0; v < grid_.num_vertices(); ++v) {
      const double col = v % 41, row = v / 41;
      for (const auto& p : list) {
        const double d2 = (col - p[0]) * (col - p[0]) + (row - p[1]) * (row - p[1]);
        s[v] += p[2] * std::exp(-d2 / 2);
      }
    }
    return s;
  }
  Mesh grid_;
  MeshTopology topo_;
};

TEST_F(Suppression, OneDominantPeakIsPromotedOverManyEqualPeaks) {
  Eigen::VectorXd single = peaks({{20, 20, 1.0}});
  std::vector<std::array<double, 3>> nine;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) nine.push_back({5.0 + 15 * a, 5.0 + 15 * b, 1.0});
  }
  Eigen::VectorXd many = peaks(nine);
  const double w_single = suppress_saliency_map(topo_, single);
  const double w_many = suppress_saliency_map(topo_, many);
  // No other local maximum: m = 0, factor 1. Eight others of height ~1: factor ~0.
  EXPECT_NEAR(w_single, 1.0, 1e-12);
  EXPECT_LT(w_many, 1e-8);
  EXPECT_NEAR(single.maxCoeff(), 1.0, 1e-12);  // normalised to [0, 1], times 1
  EXPECT_GE(single.minCoeff(), 0.0);
  EXPECT_LT(many.maxCoeff(), 1e-8);
}

TEST_F(Suppression, FactorIsSquaredGapToMeanOfOtherMaxima) {
  // One peak of 1 and eight of 0.5: after normalisation m = 0.5, factor 0.25.
  std::vector<std::array<double, 3>> list = {{20, 20, 1.0}};
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a != 1 || b != 1) list.push_back({5.0 + 15 * a, 5.0 + 15 * b, 0.5});
    }
  }
  Eigen::VectorXd s = peaks(list);
  const Eigen::VectorXd before = s;
  const double lo = before.minCoeff(), hi = before.maxCoeff();
  EXPECT_NEAR(suppress_saliency_map(topo_, s), 0.25, 1e-9);
  // The map is the [0, 1]-normalised input times the factor.
  const Eigen::VectorXd expected = (before.array() - lo) / (hi - lo) * 0.25;
  EXPECT_LE((s - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(Suppression, APlateauIsOneMaximumAndTheMinimumPlateauIsNone) {
  // Two adjacent vertices at the top (one peak, the global one) and one smaller peak on
  // a zero background (a plateau at the minimum, which must not count): m = 0.5.
  Eigen::VectorXd s = Eigen::VectorXd::Zero(grid_.num_vertices());
  s[20 * 41 + 20] = s[20 * 41 + 21] = 2.0;
  s[5 * 41 + 5] = 1.0;
  EXPECT_DOUBLE_EQ(suppress_saliency_map(topo_, s), 0.25);
  EXPECT_DOUBLE_EQ(s[20 * 41 + 21], 0.25);
  EXPECT_DOUBLE_EQ(s[5 * 41 + 5], 0.125);
  // Two separate peaks of the same height do compete: m = 1, factor 0.
  s.setZero();
  s[20 * 41 + 20] = s[5 * 41 + 5] = 3.0;
  EXPECT_DOUBLE_EQ(suppress_saliency_map(topo_, s), 0.0);
  EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0);
}

// A local maximum is born on the flank of a cone when a bump at Q outgrows Q's uphill
// neighbour (0.46, the bump's height b = 0.02): Lee's mean of the other maxima jumps
// from 0.5 (the cone's top) to (0.5 + 0.46) / 2 there; here the new maximum enters with
// its persistence b - 0.02 over the prominence, so the factor is continuous.
TEST_F(Suppression, AMaximumBornAtASaddleEntersContinuously) {
  auto map = [&](double b) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(grid_.num_vertices());
    for (int v = 0; v < grid_.num_vertices(); ++v) {
      const double col = v % 41, row = v / 41;
      s[v] = std::max(0.0, 0.5 - 0.02 * std::hypot(col - 10, row - 10));
    }
    s[30 * 41 + 30] = 1.0;  // the global maximum, on its own
    s[10 * 41 + 13] += b;   // Q, 3 spacings from the cone's top: 0.44 + b
    return s;
  };
  auto factor = [&](double b, double prominence) {
    Eigen::VectorXd s = map(b);
    return suppress_saliency_map(topo_, s, nullptr, prominence);
  };
  const double prominence = SaliencyOptions{}.suppression_prominence;
  // Below the birth only the cone's top counts: m = 0.5.
  EXPECT_NEAR(factor(0.02 - 1e-7, prominence), 0.25, 1e-12);
  EXPECT_NEAR(factor(0.02 + 1e-7, prominence), 0.25, 1e-3);
  // Halfway up the prominence Q (then 0.46 + prominence / 2) weighs 1/2:
  // m = (0.5 + (0.46 + prominence / 2) / 2) / 1.5.
  const double m = (0.5 + 0.5 * (0.46 + 0.5 * prominence)) / 1.5;
  EXPECT_NEAR(factor(0.02 + 0.5 * prominence, prominence), (1 - m) * (1 - m), 1e-12);
  // Lee's rule (prominence 0) counts Q fully at once: the jump.
  EXPECT_NEAR(factor(0.02 + 1e-7, 0.0), (1 - 0.48) * (1 - 0.48), 1e-6);
}

// The persistences come from local searches, or, for a map that would take them too
// long (noise below the prominence: every ripple a maximum, all within reach of each
// other), from the global sweep; both give the textbook union-find's answer.
TEST(Saliency, LocalSearchesAndTheGlobalSweepGiveTheReferencePersistence) {
  const Mesh m = testing::bump_plane(1.0, 101, 0.0, 0.25);  // 10,201 vertices
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const double prominence = SaliencyOptions{}.suppression_prominence;
  for (const double noise : {0.5 * prominence, 30 * prominence}) {
    Eigen::VectorXd s(m.num_vertices());
    for (Eigen::Index v = 0; v < s.size(); ++v) {
      s[v] = noise * u(rng) + 0.3 * std::exp(-m.vertices.row(v).squaredNorm() / 0.05);
    }
    s[1234] = 1.0;
    Eigen::VectorXd reference = s;
    const double expected = brute_force_suppress(m.triangles, reference);
    SaliencyWorkspace ws;
    EXPECT_NEAR(suppress_saliency_map(topo, s, &ws), expected, 1e-12) << noise;
    // Below the prominence the searches overrun their budget; well above, they do not.
    EXPECT_EQ(ws.suppression_sweeps, noise < prominence ? 1 : 0) << noise;
  }
}

TEST_F(Suppression, ConstantMapBecomesZero) {
  for (const double value : {0.0, 2.5}) {
    Eigen::VectorXd s = Eigen::VectorXd::Constant(grid_.num_vertices(), value);
    EXPECT_EQ(suppress_saliency_map(topo_, s), 0.0);
    EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Saliency, IsolatedVertexIsNoLocalMaximum) {
  // Triangle 0-1-2 plus isolated vertex 3. Map: vertex 0 the global max, vertex 3 high but
  // without neighbours; the other triangle vertices are not maxima: m = 0, factor 1.
  Triangles F(1, 3);
  F << 0, 1, 2;
  const MeshTopology topo = build_topology(F, 4);
  Eigen::VectorXd s(4);
  s << 4.0, 1.0, 0.0, 3.0;
  EXPECT_DOUBLE_EQ(suppress_saliency_map(topo, s), 1.0);
  EXPECT_DOUBLE_EQ(s[3], 0.75);
}

TEST(Saliency, RobustToDegenerateInput) {
  SaliencyOptions options;
  Eigen::VectorXd s;
  // Empty mesh.
  mesh_saliency(Positions(0, 3), build_topology(Triangles(0, 3), 0), Eigen::VectorXd(0), options,
                s);
  EXPECT_EQ(s.size(), 0);
  // All points coincide: zero bounding box, zero epsilon, zero saliency.
  Positions same = Positions::Zero(3, 3);
  Triangles F(1, 3);
  F << 0, 1, 2;
  mesh_saliency(same, build_topology(F, 3), Eigen::Vector3d(1, 2, 3), options, s);
  ASSERT_EQ(s.size(), 3);
  EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0);

  // Non-finite curvature values are missing data; isolated vertices are allowed.
  const Mesh m = testing::bump_plane(1.0, 31, 0.3, 0.25);
  Positions V(m.num_vertices() + 1, 3);
  V << m.vertices, Eigen::RowVector3d(3, 3, 3);  // far away and unconnected
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices() + 1);
  Eigen::VectorXd C(V.rows());
  C << bump_mean_curvature(m.vertices, 0.3, 0.25), 1.0;
  C[0] = std::numeric_limits<double>::quiet_NaN();
  C[17] = std::numeric_limits<double>::infinity();
  mesh_saliency(V, topo, C, options, s);
  EXPECT_TRUE(s.allFinite());
  EXPECT_GE(s.minCoeff(), 0.0);
  EXPECT_GT(s.maxCoeff(), 0.0);
  Eigen::MatrixXd maps;
  centre_surround_maps(V, C, options, maps);
  EXPECT_TRUE(maps.allFinite());
  // A vertex whose whole neighbourhood is missing has G = 0 at every scale.
  C.setConstant(std::numeric_limits<double>::quiet_NaN());
  mesh_saliency(V, topo, C, options, s);
  EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Saliency, RejectsInvalidArguments) {
  const Mesh m = testing::bump_plane(1.0, 5, 0.3, 0.25);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const Eigen::VectorXd C = Eigen::VectorXd::Ones(m.num_vertices());
  Eigen::VectorXd s;
  SaliencyOptions options;
  EXPECT_THROW(mesh_saliency(m.vertices, topo, Eigen::VectorXd::Ones(3), options, s),
               std::invalid_argument);
  EXPECT_THROW(mesh_saliency(m.vertices, build_topology(m.triangles, 30), C, options, s),
               std::invalid_argument);
  Positions bad = m.vertices;
  bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(mesh_saliency(bad, topo, C, options, s), std::invalid_argument);
  for (const double scale : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    options.scales = {2, scale};
    EXPECT_THROW(mesh_saliency(m.vertices, topo, C, options, s), std::invalid_argument);
  }
}

// Two points, C = 0 at the origin and 1 at distance d; epsilon 1 and the scale 1, so
// sigma = 1 and the surround 2. The kernel exp(-d^2 / (2 sigma^2)) - e^-2 gives
// G_sigma(0) = k / ((1 - e^-2) + k) with k the partner's weight, 0 beyond 2 sigma: the map
// passes d = 2 continuously (Lee's hard truncation jumps by e^-2 / (1 + e^-2) = 0.12 there).
TEST(Saliency, APointCrossingTheBallsEdgeChangesTheAverageContinuously) {
  const double edge = std::exp(-2.0);
  auto average = [&](double d, double sigma) {
    if (d >= 2 * sigma) return 0.0;
    const double k = std::exp(-d * d / (2 * sigma * sigma)) - edge;
    return k / ((1 - edge) + k);
  };
  auto map_at = [](double d) {
    Positions V(2, 3);
    V << 0, 0, 0, d, 0, 0;
    const Eigen::Vector2d C(0, 1);
    SaliencyOptions options;
    options.epsilon = 1;
    options.scales = {1};
    Eigen::MatrixXd maps;
    centre_surround_maps(V, C, options, maps);
    return maps(0, 0);
  };
  for (const double d : {0.5, 1.0, 1.9, 2.5, 3.5}) {
    EXPECT_NEAR(map_at(d), std::abs(average(d, 1) - average(d, 2)), 1e-12) << d;
  }
  EXPECT_NEAR(map_at(2 - 1e-9), map_at(2 + 1e-9), 1e-8);
  EXPECT_NEAR(map_at(4 - 1e-9), 0.0, 1e-8);
}

// A workspace reused across meshes of different sizes gives the same answers as none.
TEST(Saliency, WorkspaceReuseDoesNotChangeResults) {
  SaliencyWorkspace ws;
  for (const int n : {31, 12, 45}) {
    const Mesh m = testing::bump_plane(1.0, n, 0.3, 0.25);
    const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
    const Eigen::VectorXd H = bump_mean_curvature(m.vertices, 0.3, 0.25);
    Eigen::VectorXd with, without;
    mesh_saliency(m.vertices, topo, H, SaliencyOptions{}, with, &ws);
    mesh_saliency(m.vertices, topo, H, SaliencyOptions{}, without);
    EXPECT_EQ(with, without) << n;
    EXPECT_EQ(ws.centre_surround.rows(), m.num_vertices());
  }
}

// (6) Dense meshes: the sigmas whose balls hold over max_exact_neighbours (256) vertices on
// average are averaged by cells (see the header); the others stay exact. Against the exact
// path everywhere: each centre-surround map within 10% rms (relative to its own rms) and
// correlated > 0.99, the saliency correlated > 0.99 with its maximum where the exact one
// is (within 4 epsilon, and at >= 95% of the exact maximum). The 10%: the plane's exact
// maps themselves move by 1-8% rms when its vertices are shifted by +-5% of an edge (2-15%
// at +-20%); measured here 4-5% (plane) and 2-3% (sphere).
TEST(Saliency, CellApproximationAgreesWithExactOnDenseMeshes) {
  struct Case {
    const char* name;
    Mesh mesh;
    Eigen::VectorXd C;
  };
  const Mesh plane = testing::bump_plane(1.0, 200, 0.3, 0.25);  // 40,000 vertices
  const Mesh sphere = testing::icosphere(1.0, 6);               // 40,962
  const Case cases[] = {{"bump plane", plane, bump_mean_curvature(plane.vertices, 0.3, 0.25)},
                        {"icosphere", sphere, feature_field(sphere.vertices)}};
  for (const Case& c : cases) {
    const Mesh& m = c.mesh;
    const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
    SaliencyOptions exact;
    exact.max_exact_neighbours = std::numeric_limits<double>::infinity();
    SaliencyWorkspace ws_fast, ws_exact;
    Eigen::VectorXd fast, slow;
    mesh_saliency(m.vertices, topo, c.C, SaliencyOptions{}, fast, &ws_fast);
    mesh_saliency(m.vertices, topo, c.C, exact, slow, &ws_exact);
    SCOPED_TRACE(c.name);
    const int K = static_cast<int>(ws_fast.sigmas.size());
    ASSERT_EQ(K, 8);
    EXPECT_EQ(ws_exact.num_exact, K);
    // The approximation is active for the larger sigmas only (plane: sigma 6..12 epsilon,
    // sphere: 8..12), the switch where the estimated neighbours pass 256.
    ASSERT_GT(ws_fast.num_exact, 0);
    ASSERT_LT(ws_fast.num_exact, K);
    EXPECT_LE(ws_fast.mean_neighbours[ws_fast.num_exact - 1], 256);
    EXPECT_GT(ws_fast.mean_neighbours[ws_fast.num_exact], 256);
    // The exact sigmas agree to round-off (summed in another order).
    const double max_c = c.C.cwiseAbs().maxCoeff();
    EXPECT_LE(
        (ws_fast.gaussian.topRows(ws_fast.num_exact) - ws_exact.gaussian.topRows(ws_fast.num_exact))
            .cwiseAbs()
            .maxCoeff(),
        1e-12 * max_c);
    for (Eigen::Index i = 0; i < ws_fast.centre_surround.cols(); ++i) {
      const Eigen::VectorXd a = ws_fast.centre_surround.col(i), b = ws_exact.centre_surround.col(i);
      EXPECT_GT(pearson(a, b), 0.99) << "scale " << i;
      EXPECT_LT((a - b).norm(), 0.1 * b.norm()) << "scale " << i;
    }
    EXPECT_GT(pearson(fast, slow), 0.99);
    Eigen::Index top_fast, top_slow;
    fast.maxCoeff(&top_fast);
    const double top = slow.maxCoeff(&top_slow);
    EXPECT_GE(slow[top_fast], 0.95 * top);
    EXPECT_LE((m.vertices.row(top_fast) - m.vertices.row(top_slow)).norm(),
              4 * saliency_epsilon(m.vertices));
    EXPECT_TRUE(fast.allFinite());
    EXPECT_GE(fast.minCoeff(), 0.0);
  }

  // The switch and the cells do not depend on the order of the vertices (up to round-off).
  std::vector<int> order;
  const Positions V = shuffled(plane.vertices, order);
  const Eigen::VectorXd C = bump_mean_curvature(plane.vertices, 0.3, 0.25);
  Eigen::VectorXd C_shuffled(C.size());
  for (Eigen::Index i = 0; i < C.size(); ++i) C_shuffled[i] = C[order[i]];
  SaliencyWorkspace ws, ws_shuffled;
  Eigen::MatrixXd maps, maps_shuffled;
  centre_surround_maps(plane.vertices, C, SaliencyOptions{}, maps, &ws);
  centre_surround_maps(V, C_shuffled, SaliencyOptions{}, maps_shuffled, &ws_shuffled);
  EXPECT_EQ(ws.mean_neighbours, ws_shuffled.mean_neighbours);
  EXPECT_EQ(ws.num_exact, ws_shuffled.num_exact);
  double worst = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    worst = std::max(worst, (maps_shuffled.row(i) - maps.row(order[i])).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-12 * maps.maxCoeff());
}

// On meshes whose balls are small the switch keeps every sigma exact: the results are
// those of the exact path bit for bit.
TEST(Saliency, SmallBallsStayExact) {
  for (const Mesh& m : {testing::bump_plane(1.0, 50, 0.3, 0.25), testing::icosphere(1.0, 4)}) {
    const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
    const Eigen::VectorXd C = feature_field(m.vertices);
    SaliencyOptions exact;
    exact.max_exact_neighbours = std::numeric_limits<double>::infinity();
    SaliencyWorkspace ws, ws_exact;
    Eigen::VectorXd s, s_exact;
    mesh_saliency(m.vertices, topo, C, SaliencyOptions{}, s, &ws);
    mesh_saliency(m.vertices, topo, C, exact, s_exact, &ws_exact);
    EXPECT_EQ(ws.num_exact, static_cast<int>(ws.sigmas.size()));
    // The estimate ran (N > 256) and found the largest ball well below 256 vertices.
    EXPECT_LT(ws.mean_neighbours.back(), 100);
    EXPECT_TRUE(std::is_sorted(ws.mean_neighbours.begin(), ws.mean_neighbours.end()));
    EXPECT_EQ(ws.centre_surround, ws_exact.centre_surround);
    EXPECT_EQ(s, s_exact);
  }
}

// The cell path: a constant curvature still gives exactly zero maps (every sigma by cells);
// with missing values the maps stay finite and follow the exact ones (sigmas from 6
// epsilon by cells), and without any finite curvature the saliency is zero.
TEST(Saliency, CellPathHandlesConstantAndMissingCurvature) {
  SaliencyOptions cells;
  cells.max_exact_neighbours = 0;
  const Mesh sphere = testing::icosphere(2.5, 5);
  const MeshTopology sphere_topo = build_topology(sphere.triangles, sphere.num_vertices());
  SaliencyWorkspace ws;
  Eigen::VectorXd s;
  mesh_saliency(sphere.vertices, sphere_topo, Eigen::VectorXd::Constant(sphere.num_vertices(), 0.4),
                cells, s, &ws);
  EXPECT_EQ(ws.num_exact, 0);
  EXPECT_LE((ws.gaussian.array() - 0.4).abs().maxCoeff(), 1e-13);
  EXPECT_EQ(ws.centre_surround.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0);

  // Missing values in and around the bump of a 10,000-vertex plane, with the sigmas from
  // 6 epsilon (balls of ~70 vertices) on by cells.
  const Mesh m = testing::bump_plane(1.0, 100, 0.3, 0.25);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  Eigen::VectorXd C = bump_mean_curvature(m.vertices, 0.3, 0.25);
  for (Eigen::Index i = 0; i < C.size(); i += 7) {
    if (m.vertices.row(i).head<2>().norm() < 0.6) C[i] = std::numeric_limits<double>::quiet_NaN();
  }
  SaliencyOptions some_cells, exact;
  some_cells.max_exact_neighbours = 64;
  exact.max_exact_neighbours = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd approximate, slow;
  centre_surround_maps(m.vertices, C, some_cells, approximate, &ws);
  EXPECT_EQ(ws.num_exact, 4);  // {2, 3, 4, 5} epsilon
  centre_surround_maps(m.vertices, C, exact, slow);
  ASSERT_TRUE(approximate.allFinite());
  for (Eigen::Index i = 0; i < slow.cols(); ++i) {
    EXPECT_GT(pearson(approximate.col(i), slow.col(i)), 0.99) << "scale " << i;
    EXPECT_LT((approximate.col(i) - slow.col(i)).norm(), 0.1 * slow.col(i).norm()) << "scale " << i;
  }
  mesh_saliency(m.vertices, topo, C, cells, s, &ws);
  EXPECT_TRUE(s.allFinite());
  C.setConstant(std::numeric_limits<double>::quiet_NaN());
  mesh_saliency(m.vertices, topo, C, cells, s, &ws);
  EXPECT_EQ(s.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(ws.gaussian.cwiseAbs().maxCoeff(), 0.0);

  cells.max_exact_neighbours = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(mesh_saliency(m.vertices, topo, C, cells, s), std::invalid_argument);
}

}  // namespace
}  // namespace blendmetric
