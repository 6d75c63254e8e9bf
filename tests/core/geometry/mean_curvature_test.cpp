#include "blendmetric/geometry/mean_curvature.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "blendmetric/geometry/normals.h"
#include "support/analytic_meshes.h"

namespace blendmetric {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

Eigen::VectorXd mean_curvature(const Mesh& m, std::vector<int>* boundary = nullptr) {
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  Positions n;
  vertex_normals(m.vertices, m.triangles, topo, n);
  Eigen::VectorXd h;
  cotan_mean_curvature(m.vertices, m.triangles, topo, n, h, boundary);
  return h;
}

TEST(CotanMeanCurvature, SphereIsOneOverR) {
  // The cotangent formula is second-order accurate on the near-uniform icosphere:
  // 1% at level 4 (2,562 vertices) is a loose bound.
  const Eigen::VectorXd h = mean_curvature(testing::icosphere(2.0, 4));
  std::vector<double> err;
  for (Eigen::Index i = 0; i < h.size(); ++i) err.push_back(std::abs(h[i] - 0.5) / 0.5);
  EXPECT_LT(median(err), 0.01);
  EXPECT_GT(h.minCoeff(), 0.0);  // convex with outward normals: positive
}

TEST(CotanMeanCurvature, CylinderInteriorAndBoundary) {
  // H = 1/(2r) on a cylinder; rim vertices are boundary and reported as such.
  const Mesh m = testing::cylinder(0.5, 2.0, 64, 33);
  std::vector<int> boundary;
  const Eigen::VectorXd h = mean_curvature(m, &boundary);
  EXPECT_EQ(boundary.size(), 128u);
  std::vector<double> err;
  for (Eigen::Index i = 0; i < h.size(); ++i) {
    if (std::abs(m.vertices(i, 2)) < 0.99) err.push_back(std::abs(h[i] - 1.0) / 1.0);
  }
  EXPECT_LT(median(err), 0.01);
  for (int b : boundary) EXPECT_EQ(h[b], 0.0);
}

TEST(CotanMeanCurvature, TorusSignChangesInside) {
  // Torus R=2, r=1: H = (1 + cos t / (2 + cos t)) / 2, between 0 (inside) and 2/3.
  const Mesh m = testing::torus(2.0, 1.0, 120, 60);
  const Eigen::VectorXd h = mean_curvature(m);
  std::vector<double> err;
  for (Eigen::Index i = 0; i < h.size(); ++i) {
    const double rho = std::hypot(m.vertices(i, 0), m.vertices(i, 1));
    const double c = rho - 2.0;  // cos(theta) for r = 1
    const double expected = 0.5 * (1 + c / (2 + c));
    err.push_back(std::abs(h[i] - expected));
  }
  EXPECT_LT(median(err), 0.01);  // absolute, in units of 1/r
}

}  // namespace
}  // namespace blendmetric
