#include "blendmetric/geometry/curvature.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "blendmetric/geometry/normals.h"
#include "support/analytic_meshes.h"

// Error measures. Curvature errors are relative to the largest principal curvature
// magnitude of the exact surface at that vertex (1/R on a sphere, 1/r on a cylinder or
// torus tube), because k_min crosses zero on the torus and is zero on the cylinder.
//
// Where the tolerances come from. Eq. 2 averages edge dihedral angles over a ball of
// radius r = radius_factor x h (h the mean edge length), so it has two error terms:
//   - discretisation O((h/r)^1.5): the sphere cuts the edge lines at the ball's rim
//     (a Riemann sum of chord lengths). |B| samples area on the same edges, which
//     cancels the part common to all edge directions; what is left is the difference
//     between edge directions of different spacing, 1-2% at the default r = 2.3 h on
//     the finer meshes below (and up to ~6% on grids of aspect ratio 2 or more).
//   - smoothing O((r k)^2): the ball spans a curved patch, so edges near its rim tilt
//     out of the tangent plane and the curvature varies across it. This dominates on
//     the coarse meshes, where r is a sizeable fraction of the radius of curvature.
// Each test states which one sets its bound.

namespace blendmetric {
namespace {

using Vec3 = Eigen::Vector3d;

struct Solved {
  Mesh mesh;
  MeshTopology topo;
  CurvatureField field;
};

Solved solve(Mesh mesh, const CurvatureOptions& options = {}) {
  Solved s{std::move(mesh), {}, {}};
  s.topo = build_topology(s.mesh.triangles, s.mesh.num_vertices());
  normal_cycle_curvature(s.mesh.vertices, s.mesh.triangles, s.topo, options, s.field);
  return s;
}

double median(std::vector<double> v) {
  EXPECT_FALSE(v.empty());
  if (v.empty()) return INFINITY;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

Vec3 row(const Positions& P, int i) { return P.row(i).transpose(); }

// Median errors of k_min and k_max against exact values, over the vertices `use` keeps.
struct Errors {
  double k_min, k_max;
  int count;
};
struct Exact {
  double k_min, k_max, scale;
};
Errors errors(const Solved& s, const std::function<bool(const Vec3&)>& use,
              const std::function<Exact(const Vec3&)>& exact) {
  std::vector<double> e_min, e_max;
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    const Vec3 p = row(s.mesh.vertices, v);
    if (!use(p)) continue;
    const Exact k = exact(p);
    e_min.push_back(std::abs(s.field.k_min[v] - k.k_min) / k.scale);
    e_max.push_back(std::abs(s.field.k_max[v] - k.k_max) / k.scale);
  }
  return {median(e_min), median(e_max), static_cast<int>(e_min.size())};
}

// Angle in degrees between two lines (directions up to sign).
double line_angle_deg(const Vec3& a, const Vec3& b) {
  const double c = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return std::acos(c) * 180 / M_PI;
}

bool all_finite(const CurvatureField& f) {
  return f.k_min.allFinite() && f.k_max.allFinite() && f.dir_min.allFinite() &&
         f.dir_max.allFinite() && f.ball_area.allFinite();
}

void flip_orientation(Mesh& m) { m.triangles.col(1).swap(m.triangles.col(2)); }

// ---- Torus R = 2, r = 1: theta is the tube angle, 0 on the outer equator.
constexpr double kTorusR = 2, kTorusr = 1;
double torus_cos_theta(const Vec3& p) { return (std::hypot(p.x(), p.y()) - kTorusR) / kTorusr; }
Exact torus_exact(const Vec3& p) {
  const double c = torus_cos_theta(p);
  // k1 = 1/r around the tube, k2 = cos(theta) / (R + r cos(theta)) around the axis.
  return {c / (kTorusR + kTorusr * c), 1 / kTorusr, 1 / kTorusr};
}
// Unit tangent of the tube circle through p (the direction of k1 = k_max).
Vec3 torus_tube_direction(const Vec3& p) {
  const double rho = std::hypot(p.x(), p.y());
  const double c = torus_cos_theta(p), s = p.z() / kTorusr;
  return Vec3(-s * p.x() / rho, -s * p.y() / rho, c);
}
// Unit tangent of the circle around the axis through p (the direction of k2 = k_min).
Vec3 torus_axis_direction(const Vec3& p) {
  const double rho = std::hypot(p.x(), p.y());
  return Vec3(-p.y() / rho, p.x() / rho, 0);
}

// 1,800 vertices: enough for the exact invariance checks, which need no accuracy.
Mesh small_torus() { return testing::torus(kTorusR, kTorusr, 60, 30); }

// ---------------------------------------------------------------------------------
// Normals

TEST(Normals, FaceNormalsAreUnitAndOutwardDegenerateIsZero) {
  Mesh m = testing::icosphere(1.0, 2);
  Triangles F(m.num_triangles() + 1, 3);
  F << m.triangles, 0, 0, 1;  // repeated corner: zero area
  Positions N;
  face_normals(m.vertices, F, N);
  ASSERT_EQ(N.rows(), F.rows());
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Vec3 centroid =
        (row(m.vertices, F(t, 0)) + row(m.vertices, F(t, 1)) + row(m.vertices, F(t, 2))) / 3;
    EXPECT_NEAR(row(N, t).norm(), 1.0, 1e-12);
    EXPECT_GT(row(N, t).dot(centroid.normalized()), 0.99);  // outward, ~radial
  }
  EXPECT_EQ(row(N, m.num_triangles()), Vec3::Zero());
}

TEST(Normals, VertexNormalsAreRadialOnSphereAndZeroWhenIsolated) {
  Mesh m = testing::icosphere(2.0, 3);
  const int isolated = m.num_vertices();
  m.vertices.conservativeResize(isolated + 1, 3);
  m.vertices.row(isolated) << 10, 10, 10;
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  Positions N;
  vertex_normals(m.vertices, m.triangles, topo, N);
  for (int v = 0; v < isolated; ++v) {
    EXPECT_NEAR(row(N, v).norm(), 1.0, 1e-12);
    // Area-weighted normals of an icosphere deviate from radial by well under 1 degree.
    EXPECT_LT(line_angle_deg(row(N, v), row(m.vertices, v)), 1.0);
    EXPECT_GT(row(N, v).dot(row(m.vertices, v)), 0);
  }
  EXPECT_EQ(row(N, isolated), Vec3::Zero());
}

TEST(Normals, VertexWithOnlyDegenerateTrianglesBorrowsNeighbourNormals) {
  Mesh m = testing::icosphere(1.0, 2);
  // Vertex `mid` on the chord between two neighbours a and b, used only by the
  // zero-area triangle (a, b, mid): its own weighted sum is zero.
  const MeshTopology clean = build_topology(m.triangles, m.num_vertices());
  const int a = clean.edges[0][0], b = clean.edges[0][1];
  const int mid = m.num_vertices();
  m.vertices.conservativeResize(mid + 1, 3);
  m.vertices.row(mid) = 0.5 * (m.vertices.row(a) + m.vertices.row(b));
  m.triangles.conservativeResize(m.num_triangles() + 1, 3);
  m.triangles.row(m.num_triangles() - 1) << a, b, mid;
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  Positions N;
  vertex_normals(m.vertices, m.triangles, topo, N);
  EXPECT_NEAR(row(N, mid).norm(), 1.0, 1e-12);
  EXPECT_LT(line_angle_deg(row(N, mid), row(m.vertices, mid)), 10.0);  // about radial
  EXPECT_GT(row(N, mid).dot(row(m.vertices, mid)), 0);
}

// ---------------------------------------------------------------------------------
// Helpers of the curvature API

TEST(Curvature, MeanEdgeLengthOfUnitSquare) {
  Positions V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Triangles F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  const MeshTopology topo = build_topology(F, 4);
  EXPECT_NEAR(mean_edge_length(V, topo), (4 + std::sqrt(2.0)) / 5, 1e-15);
  EXPECT_EQ(mean_edge_length(V, build_topology(Triangles(0, 3), 4)), 0.0);
}

TEST(Curvature, DefaultRadiusIsFactorTimesMeanEdgeLength) {
  const Solved s = solve(testing::icosphere(1.0, 2));
  EXPECT_DOUBLE_EQ(s.field.radius,
                   CurvatureOptions{}.radius_factor * mean_edge_length(s.mesh.vertices, s.topo));
  CurvatureOptions fixed;
  fixed.radius = 0.123;
  EXPECT_EQ(solve(testing::icosphere(1.0, 2), fixed).field.radius, 0.123);
}

// |B| by hand for a ball that a mesh edge crosses with both ends outside.
// Triangles (v, p, q) (right angle at v) and (p, s, q), all in z = 0:
//   v = (0,0), p = (1,-1), q = (1,1), s = (3,0), r = 1.2.
// Cotangent area shares: in (v,p,q) the 45-degree corners give edges vp and vq 1/4 *
// cot 45 * |e|^2 = 0.5 each, pq (opposite the right angle) 0. In (p,s,q) pq gets 1/4 *
// cot(s) * 4 with cot(s) = 0.75, i.e. 0.75. Inside the ball: vp and vq to length 1.2 of
// sqrt 2; pq (at distance 1, ends at sqrt 2 > r) the chord 2 sqrt(r^2 - 1) of length 2;
// ps and qs not at all. A walk that only followed vertices inside the ball would miss
// pq and give 0.8485 instead of 1.3460.
TEST(Curvature, BallAreaCountsEdgesCrossingWithBothEndsOutside) {
  Mesh m;
  m.vertices.resize(4, 3);
  m.vertices << 0, 0, 0, 1, -1, 0, 1, 1, 0, 3, 0, 0;
  m.triangles.resize(2, 3);
  m.triangles << 0, 1, 2, 1, 3, 2;
  CurvatureOptions options;
  options.radius = 1.2;
  const Solved s = solve(m, options);
  const double r = 1.2;
  const double expected = 2 * 0.5 * (r / std::sqrt(2.0)) + 0.75 * (2 * std::sqrt(r * r - 1) / 2);
  EXPECT_NEAR(s.field.ball_area[0], expected, 1e-12);
  EXPECT_EQ(s.field.k_min[0], 0.0);  // flat
  EXPECT_EQ(s.field.k_max[0], 0.0);
}

// Eq. 2 summed edge by edge over the whole mesh, written out here apart from the library:
// on a closed convex surface with a small ball, the edges that meet the ball are exactly
// those the walk reaches, so the walk (its vertex stars and corrections for the edges
// that leave the ball, or cross it with both ends outside) must give the same |B| and
// principal curvatures up to round-off. The icosphere (mean edge 0.15) is jittered by up
// to 0.03 per coordinate, so triangles are irregular and 59 of 1,280 obtuse (their
// clamped area shares count too).
TEST(Curvature, BallSumsEqualEdgeByEdgeSumsOverTheWholeMesh) {
  Mesh m = testing::icosphere(1.0, 3);
  std::uint64_t state = 12345;
  auto uniform = [&state] {  // in [-1, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-52 - 1;
  };
  for (int v = 0; v < m.num_vertices(); ++v) {
    for (int c = 0; c < 3; ++c) m.vertices(v, c) += 0.03 * uniform();
  }
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const Positions& V = m.vertices;
  const Triangles& F = m.triangles;
  // Per edge: beta ebar ebar^T (6) and its area share, as documented in curvature.h.
  std::vector<std::array<double, 6>> bee(topo.edges.size());
  std::vector<double> share(topo.edges.size(), 0.0), length(topo.edges.size());
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const int a = topo.edges[e][0], b = topo.edges[e][1];
    const Vec3 d = row(V, b) - row(V, a);
    length[e] = d.norm();
    Vec3 n[2];
    bool forward[2];
    for (int side = 0; side < 2; ++side) {
      const int t = topo.edge_triangles[e][side];
      ASSERT_GE(t, 0);  // closed
      const Vec3 p[3] = {row(V, F(t, 0)), row(V, F(t, 1)), row(V, F(t, 2))};
      n[side] = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
      const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
      double corner[3], total = 0;
      int opposite = -1;
      forward[side] = false;
      for (int k = 0; k < 3; ++k) {
        const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
        const double cot = u.dot(w) / u.cross(w).norm();
        corner[k] = std::max(0.0, 0.25 * cot * (w - u).squaredNorm());
        total += corner[k];
        if (F(t, k) != a && F(t, k) != b) opposite = k;
        if (F(t, k) == a && F(t, (k + 1) % 3) == b) forward[side] = true;
      }
      share[e] += corner[opposite] * area / total;
    }
    ASSERT_NE(forward[0], forward[1]);
    const Vec3 dir = (forward[0] ? d : Vec3(-d)) / length[e];
    const double beta = std::atan2(n[0].cross(n[1]).dot(dir), n[0].dot(n[1]));
    const Vec3 u = d / length[e];
    bee[e] = {beta * u.x() * u.x(), beta * u.x() * u.y(), beta * u.x() * u.z(),
              beta * u.y() * u.y(), beta * u.y() * u.z(), beta * u.z() * u.z()};
  }
  Positions normals;
  vertex_normals(V, F, topo, normals);
  for (double radius : {0.23, 0.5}) {  // ~1.5 and ~3.3 edges: few and many edges inside
    CurvatureOptions options;
    options.radius = radius;
    const Solved s = solve(m, options);
    double worst_area = 0, worst_k = 0;
    for (int v = 0; v < m.num_vertices(); v += 7) {
      const Vec3 c = row(V, v);
      Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
      double area = 0;
      for (size_t e = 0; e < topo.edges.size(); ++e) {
        // |e ∩ B| by solving |p_a + s d - c| = r for s in [0, 1].
        const Vec3 pa = row(V, topo.edges[e][0]), d = row(V, topo.edges[e][1]) - pa;
        const double A = d.squaredNorm(), B = 2 * d.dot(pa - c),
                     C = (pa - c).squaredNorm() - radius * radius;
        const double disc = B * B - 4 * A * C;
        if (disc <= 0) continue;
        const double s0 = std::max(0.0, (-B - std::sqrt(disc)) / (2 * A));
        const double s1 = std::min(1.0, (-B + std::sqrt(disc)) / (2 * A));
        if (s1 <= s0) continue;
        const double inside = (s1 - s0) * length[e];
        const auto& w = bee[e];
        T += inside *
             (Eigen::Matrix3d() << w[0], w[1], w[2], w[1], w[3], w[4], w[2], w[4], w[5]).finished();
        area += inside * share[e] / length[e];
      }
      T /= area;
      // The principal curvatures: T restricted to the tangent plane, i.e. the eigenvalues
      // of P T P (P = I - n n^T) other than its exact 0 along n.
      const Vec3 n = row(normals, v);
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(P * T * P);
      int normal = 0;
      for (int k = 1; k < 3; ++k) {
        if (std::abs(eigen.eigenvectors().col(k).dot(n)) >
            std::abs(eigen.eigenvectors().col(normal).dot(n)))
          normal = k;
      }
      const int lo = normal == 0 ? 1 : 0, hi = normal == 2 ? 1 : 2;
      worst_area = std::max(worst_area, std::abs(s.field.ball_area[v] - area) / area);
      worst_k = std::max(worst_k, std::abs(s.field.k_min[v] - eigen.eigenvalues()[lo]));
      worst_k = std::max(worst_k, std::abs(s.field.k_max[v] - eigen.eigenvalues()[hi]));
    }
    // Round-off of sums over up to ~300 edges in another order (curvatures ~1).
    EXPECT_LT(worst_area, 1e-12) << "radius " << radius;
    EXPECT_LT(worst_k, 1e-11) << "radius " << radius;
  }
}

// Archimedes: the part of a sphere inside a ball centred on it has area pi r^2
// exactly. |B| samples area on the edges, so it carries the rim discretisation error
// (chord sums of edge lines, O((h/r)^1.5), ~1-2% at r = 5 h); 4% bounds it.
TEST(Curvature, BallAreaOnSphereMatchesArchimedes) {
  CurvatureOptions options;
  options.radius = 0.2;  // icosphere level 5 of radius 1: h ~ 0.038, r ~ 5 h
  const Solved s = solve(testing::icosphere(1.0, 5), options);
  std::vector<double> ratio;
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    ratio.push_back(s.field.ball_area[v] / (M_PI * 0.2 * 0.2));
  }
  EXPECT_NEAR(median(ratio), 1.0, 0.04);
}

// ---------------------------------------------------------------------------------
// Analytic surfaces, default options, two resolutions each.

// Sphere R = 1.5: k_min = k_max = 1/R. Coarse (level 3, 642 vertices): r = 2.3 h is
// 0.35 R, so edges near the rim tilt up to 0.35 rad out of the tangent plane and
// lose ~(r/R)^2 / 4 ~ 3% of their tangential weight (smoothing term): bound 6%. Fine
// (level 5, 10,242 vertices): r = 0.09 R, the smoothing term is < 0.3% and the rim
// discretisation dominates: bound 2%.
TEST(Curvature, SphereBothCurvaturesAreOneOverR) {
  const double R = 1.5;
  const auto exact = [R](const Vec3&) { return Exact{1 / R, 1 / R, 1 / R}; };
  const auto all = [](const Vec3&) { return true; };
  for (const auto& [level, bound] : {std::pair{3, 0.06}, std::pair{5, 0.02}}) {
    SCOPED_TRACE(level);
    const Solved s = solve(testing::icosphere(R, level));
    const Errors e = errors(s, all, exact);
    EXPECT_LT(e.k_min, bound);
    EXPECT_LT(e.k_max, bound);
    // Sign: outward normals on a convex surface give positive curvature everywhere.
    EXPECT_GT(s.field.k_min.minCoeff(), 0.0);
    EXPECT_TRUE(all_finite(s.field));
  }
}

// Flipping every triangle turns the sphere concave: both curvatures become -1/R.
TEST(Curvature, FlippedSphereIsNegative) {
  const double R = 1.5;
  Mesh m = testing::icosphere(R, 4);
  flip_orientation(m);
  const Solved s = solve(m);
  EXPECT_LT(s.field.k_max.maxCoeff(), 0.0);
  std::vector<double> k(s.field.k_max.data(), s.field.k_max.data() + s.field.k_max.size());
  EXPECT_NEAR(median(k), -1 / R, 0.03 / R);  // level 4: between the two bounds above
}

// Open cylinder of radius 0.8 along z, height 4: k_min = 0 along the axis, k_max = 1/r
// around it. Vertices within the ball radius of a rim are skipped (their balls are cut
// by the boundary). The quads are planar, so only the edges along z bend: k_min must
// come out ~0 (an eigenvalue mix-up would put 1/r there), and 1/r suffers only the rim
// discretisation along one edge direction (1.5-1.6% measured at both resolutions, which
// have the same r/h): bound 2.5% on the coarse and 2% on the fine mesh.
TEST(Curvature, CylinderMinAlongAxisMaxAround) {
  const double radius = 0.8, height = 4;
  const auto exact = [radius](const Vec3&) { return Exact{0, 1 / radius, 1 / radius}; };
  for (const auto& [around, along, bound] : {std::tuple{40, 31, 0.025}, std::tuple{80, 61, 0.02}}) {
    SCOPED_TRACE(around);
    const Solved s = solve(testing::cylinder(radius, height, around, along));
    const double r = s.field.radius;
    const auto interior = [&](const Vec3& p) { return std::abs(p.z()) < height / 2 - r; };
    const Errors e = errors(s, interior, exact);
    EXPECT_GT(e.count, s.mesh.num_vertices() / 2);
    EXPECT_LT(e.k_min, 0.01);
    EXPECT_LT(e.k_max, bound);
    for (int v = 0; v < s.mesh.num_vertices(); ++v) {
      const Vec3 p = row(s.mesh.vertices, v);
      if (!interior(p)) continue;
      // By symmetry the grid gives the exact directions; 1 degree is rounding slack.
      ASSERT_LT(line_angle_deg(row(s.field.dir_min, v), Vec3::UnitZ()), 1.0) << v;
      ASSERT_LT(line_angle_deg(row(s.field.dir_max, v), Vec3(-p.y(), p.x(), 0)), 1.0) << v;
    }
    EXPECT_TRUE(all_finite(s.field));  // rim vertices (boundary edges) included
  }
}

// Torus R = 2, r = 1: k_max = k1 = 1 around the tube, k_min = k2 = cos/(2 + cos).
// Coarse 90 x 45 grid (4,050 vertices): both error terms ~2.5% (rim discretisation on
// the inner side, where the grid has aspect ratio 3, and r k = 0.37): bound 4%. Fine
// 180 x 90 (16,200 vertices): r k = 0.18, measured 1.2-1.6%: bound 2%.
TEST(Curvature, TorusPrincipalCurvaturesAndDirections) {
  const auto all = [](const Vec3&) { return true; };
  for (const auto& [around, tube, bound] : {std::tuple{90, 45, 0.04}, std::tuple{180, 90, 0.02}}) {
    SCOPED_TRACE(around);
    const Solved s = solve(testing::torus(kTorusR, kTorusr, around, tube));
    const Errors e = errors(s, all, torus_exact);
    EXPECT_LT(e.k_min, bound);
    EXPECT_LT(e.k_max, bound);
    for (int v = 0; v < s.mesh.num_vertices(); ++v) {
      const Vec3 p = row(s.mesh.vertices, v);
      // k_max is around the tube, k_min around the axis (swapped eigenvectors fail).
      ASSERT_LT(line_angle_deg(row(s.field.dir_max, v), torus_tube_direction(p)), 1.0) << v;
      ASSERT_LT(line_angle_deg(row(s.field.dir_min, v), torus_axis_direction(p)), 1.0) << v;
    }
  }
}

// Gaussian curvature k_min k_max is negative on the inner half of the torus and positive
// on the outer half. Away from the two circles where it vanishes (|cos theta| >= 0.3,
// so |k2| >= 0.13, well above the largest per-vertex error of ~0.08) the sign must be
// right at every vertex.
TEST(Curvature, TorusGaussianCurvatureSignInsideVsOutside) {
  const Solved s = solve(testing::torus(kTorusR, kTorusr, 90, 45));
  int inner = 0, outer = 0;
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    const double c = torus_cos_theta(row(s.mesh.vertices, v));
    const double K = s.field.k_min[v] * s.field.k_max[v];
    if (c <= -0.3) {
      ++inner;
      EXPECT_LT(K, 0) << v;
    } else if (c >= 0.3) {
      ++outer;
      EXPECT_GT(K, 0) << v;
    }
  }
  EXPECT_GT(inner, 1000);
  EXPECT_GT(outer, 1000);
}

// ---------------------------------------------------------------------------------
// Invariances. The operations below are exact up to rounding, so the bounds are
// rounding-level; expected values come from the unchanged mesh, not from constants.

TEST(Curvature, FlippingOrientationNegatesAndSwaps) {
  const Solved a = solve(small_torus());
  Mesh flipped = a.mesh;
  flip_orientation(flipped);
  const Solved b = solve(flipped);
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    ASSERT_NEAR(b.field.k_min[v], -a.field.k_max[v], 1e-9) << v;
    ASSERT_NEAR(b.field.k_max[v], -a.field.k_min[v], 1e-9) << v;
    // The new minimum is the old maximum, so it keeps the old maximum's direction.
    ASSERT_LT(line_angle_deg(row(b.field.dir_min, v), row(a.field.dir_max, v)), 1e-3) << v;
  }
}

TEST(Curvature, UniformScalingDividesCurvature) {
  const double scale = 3.7;
  const Solved a = solve(small_torus());
  Mesh scaled = a.mesh;
  scaled.vertices *= scale;
  const Solved b = solve(scaled);  // default radius scales with the mean edge length
  EXPECT_NEAR(b.field.radius, scale * a.field.radius, 1e-12);
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    ASSERT_NEAR(b.field.k_min[v], a.field.k_min[v] / scale, 1e-9) << v;
    ASSERT_NEAR(b.field.k_max[v], a.field.k_max[v] / scale, 1e-9) << v;
    ASSERT_NEAR(b.field.ball_area[v], a.field.ball_area[v] * scale * scale, 1e-9) << v;
  }
}

TEST(Curvature, RigidMotionLeavesCurvatureUnchanged) {
  const Solved a = solve(small_torus());
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(5, -3, 2);
  Mesh moved = a.mesh;
  moved.vertices = (a.mesh.vertices * Q.transpose()).rowwise() + shift;
  const Solved b = solve(moved);
  for (int v = 0; v < a.mesh.num_vertices(); ++v) {
    ASSERT_NEAR(b.field.k_min[v], a.field.k_min[v], 1e-9) << v;
    ASSERT_NEAR(b.field.k_max[v], a.field.k_max[v], 1e-9) << v;
    ASSERT_LT(line_angle_deg(row(b.field.dir_min, v), Q * row(a.field.dir_min, v)), 1e-3) << v;
  }
}

// Ordering and frame: k_min <= k_max; the directions are unit, orthogonal, tangent.
TEST(Curvature, OutputsAreOrderedOrthonormalTangentFrames) {
  const Solved s = solve(small_torus());
  Positions N;
  vertex_normals(s.mesh.vertices, s.mesh.triangles, s.topo, N);
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    const Vec3 d1 = row(s.field.dir_min, v), d2 = row(s.field.dir_max, v);
    ASSERT_LE(s.field.k_min[v], s.field.k_max[v]);
    ASSERT_NEAR(d1.norm(), 1, 1e-12);
    ASSERT_NEAR(d2.norm(), 1, 1e-12);
    ASSERT_NEAR(d1.dot(d2), 0, 1e-12);
    ASSERT_NEAR(d1.dot(row(N, v)), 0, 1e-12);
    ASSERT_NEAR(d1.cross(d2).dot(row(N, v)), 1, 1e-12);  // right-handed with the normal
  }
}

// A reused workspace must give the same result as a fresh one: after a call on another
// mesh, and after a call on the same connectivity with other positions (the per-
// expression use; stale per-ball marks or per-edge terms would show).
TEST(Curvature, WorkspaceReuseIsDeterministic) {
  const Solved fresh = solve(small_torus());
  Mesh squashed = fresh.mesh;
  squashed.vertices.col(2) *= 0.5;
  const Solved fresh_squashed = solve(squashed);
  const Solved other = solve(testing::icosphere(1.0, 3));
  CurvatureWorkspace ws;
  CurvatureField f;
  normal_cycle_curvature(fresh.mesh.vertices, fresh.mesh.triangles, fresh.topo, {}, f, ws);
  normal_cycle_curvature(other.mesh.vertices, other.mesh.triangles, other.topo, {}, f, ws);
  normal_cycle_curvature(fresh.mesh.vertices, fresh.mesh.triangles, fresh.topo, {}, f, ws);
  EXPECT_EQ(f.k_min, fresh.field.k_min);
  EXPECT_EQ(f.k_max, fresh.field.k_max);
  EXPECT_EQ(f.dir_min, fresh.field.dir_min);
  normal_cycle_curvature(squashed.vertices, squashed.triangles, fresh.topo, {}, f, ws);
  EXPECT_EQ(f.k_min, fresh_squashed.field.k_min);
  EXPECT_EQ(f.k_max, fresh_squashed.field.k_max);
  EXPECT_EQ(f.ball_area, fresh_squashed.field.ball_area);
}

// Only the edges that the requested balls reach are evaluated, and the caller may supply
// the vertex normals: at the requested vertices the results are those of the full
// computation bit for bit, and a reused workspace holds no stale terms from a previous
// subset (each call evaluates the edges of its own balls).
TEST(Curvature, SubsetWithSuppliedNormalsEqualsFullComputation) {
  const Solved full = solve(small_torus());
  const Mesh& m = full.mesh;
  Positions normals;
  vertex_normals(m.vertices, m.triangles, full.topo, normals);
  CurvatureWorkspace ws;
  CurvatureField f;
  std::vector<int> first = {0, 7, 40, 41, 42, 100};
  std::vector<int> second;
  for (int v = 3; v < m.num_vertices(); v += 11) second.push_back(v);
  for (const std::vector<int>* subset : {&first, &second}) {
    CurvatureOptions options;
    options.vertices = subset;
    options.normals = &normals;
    normal_cycle_curvature(m.vertices, m.triangles, full.topo, options, f, ws);
    for (int v : *subset) {
      EXPECT_EQ(f.k_min[v], full.field.k_min[v]) << v;
      EXPECT_EQ(f.k_max[v], full.field.k_max[v]) << v;
      EXPECT_EQ(f.ball_area[v], full.field.ball_area[v]) << v;
      EXPECT_EQ(f.dir_min.row(v), full.field.dir_min.row(v)) << v;
    }
  }
  CurvatureOptions wrong;
  const Positions too_few = normals.topRows(3);
  wrong.normals = &too_few;
  EXPECT_THROW(normal_cycle_curvature(m.vertices, m.triangles, full.topo, wrong, f, ws),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------
// Neighbourhood and robustness

// A thick shell: outer wall R = 1 facing out, inner wall R = 0.97 facing into the
// cavity (curvature -1/0.97), 0.03 apart, separate components. A ball of radius 0.15
// reaches across the gap; gathering it by distance alone would mix the two walls'
// opposite dihedral angles and give ~0. The walk over connectivity keeps them apart.
// Bound 3%: level 4 with r ~ 2 h, as in the sphere test.
TEST(Curvature, BallFollowsConnectivityNotDistance) {
  Mesh outer = testing::icosphere(1.0, 4), inner = testing::icosphere(0.97, 4);
  flip_orientation(inner);
  const int n = outer.num_vertices();
  Mesh shell;
  shell.vertices.resize(2 * n, 3);
  shell.vertices << outer.vertices, inner.vertices;
  shell.triangles.resize(2 * outer.num_triangles(), 3);
  shell.triangles << outer.triangles, (inner.triangles.array() + n).matrix();
  CurvatureOptions options;
  options.radius = 0.15;
  const Solved s = solve(shell, options);
  std::vector<double> out_err, in_err;
  for (int v = 0; v < n; ++v) {
    out_err.push_back(std::abs(s.field.k_min[v] - 1.0));
    in_err.push_back(std::abs(s.field.k_max[n + v] + 1 / 0.97) * 0.97);
  }
  EXPECT_LT(median(out_err), 0.03);
  EXPECT_LT(median(in_err), 0.03);
}

// Degenerate input: a zero-area triangle on the chord of an edge (making that edge
// non-manifold), a triangle with a repeated corner, a zero-length edge to a duplicated
// vertex, and an isolated vertex. Everything stays finite, the isolated vertex gets
// zero curvature and no frame, and vertices whose balls do not reach the defects get
// exactly the curvature of the clean mesh.
TEST(Curvature, DegenerateTrianglesAndIsolatedVertexStayFinite) {
  const Mesh clean = testing::icosphere(1.0, 3);
  CurvatureOptions options;
  options.radius = 0.3;
  const Solved reference = solve(clean, options);
  const MeshTopology& topo = reference.topo;
  const int a = topo.edges[0][0], b = topo.edges[0][1];
  const int c = clean.triangles(5, 0), d = clean.triangles(5, 1);

  Mesh m = clean;
  const int n = clean.num_vertices(), mid = n, duplicate = n + 1, isolated = n + 2;
  m.vertices.conservativeResize(n + 3, 3);
  m.vertices.row(mid) = 0.5 * (clean.vertices.row(a) + clean.vertices.row(b));
  m.vertices.row(duplicate) = clean.vertices.row(c);
  m.vertices.row(isolated) << 5, 5, 5;
  const int nt = clean.num_triangles();
  m.triangles.conservativeResize(nt + 3, 3);
  m.triangles.row(nt) << a, b, mid;            // zero area; edge (a, b) now non-manifold
  m.triangles.row(nt + 1) << c, c, d;          // repeated corner
  m.triangles.row(nt + 2) << c, duplicate, d;  // zero-length edge (c, duplicate)
  const Solved s = solve(m, options);

  EXPECT_TRUE(all_finite(s.field));
  EXPECT_EQ(s.field.k_min[isolated], 0.0);
  EXPECT_EQ(s.field.k_max[isolated], 0.0);
  EXPECT_EQ(s.field.ball_area[isolated], 0.0);
  EXPECT_EQ(row(s.field.dir_min, isolated), Vec3::Zero());
  int far = 0;
  for (int v = 0; v < n; ++v) {
    const Vec3 p = row(clean.vertices, v);
    bool near_defect = false;
    for (const int x : {a, b, c, d}) near_defect |= (p - row(clean.vertices, x)).norm() < 0.7;
    // Positive curvature of the order of the sphere's near the defects too.
    EXPECT_GT(s.field.k_min[v], 0.3) << v;
    EXPECT_LT(s.field.k_max[v], 3.0) << v;
    if (near_defect) continue;
    ++far;
    ASSERT_EQ(s.field.k_min[v], reference.field.k_min[v]) << v;
    ASSERT_EQ(s.field.k_max[v], reference.field.k_max[v]) << v;
  }
  EXPECT_GT(far, n / 2);
}

TEST(Curvature, TinyZeroAndHugeRadiiStayFinite) {
  const Mesh m = testing::icosphere(1.0, 2);
  for (const double radius : {1e-300, 1e-9, 1e6}) {
    SCOPED_TRACE(radius);
    CurvatureOptions options;
    options.radius = radius;
    const Solved s = solve(m, options);
    EXPECT_TRUE(all_finite(s.field));
    EXPECT_GE(s.field.k_min.minCoeff(), 0.0);  // still convex
  }
  CurvatureOptions none;
  none.radius_factor = 0;  // radius 0: empty balls
  const Solved s = solve(m, none);
  EXPECT_TRUE(all_finite(s.field));
  EXPECT_EQ(s.field.k_min.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(s.field.k_max.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Curvature, MismatchedTopologyThrows) {
  const Mesh m = testing::icosphere(1.0, 1), other = testing::icosphere(1.0, 0);
  const MeshTopology topo = build_topology(other.triangles, other.num_vertices());
  CurvatureField f;
  EXPECT_THROW(normal_cycle_curvature(m.vertices, m.triangles, topo, {}, f), std::invalid_argument);
}

}  // namespace
}  // namespace blendmetric
