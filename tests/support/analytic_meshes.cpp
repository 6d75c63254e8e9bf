#include "support/analytic_meshes.h"

#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace blendmetric::testing {
namespace {

Mesh from_lists(const std::vector<Eigen::RowVector3d>& v,
                const std::vector<std::array<int, 3>>& f) {
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = v[i];
  for (const auto& t : f) {
    m.polygon_indices.insert(m.polygon_indices.end(), t.begin(), t.end());
    m.polygon_offsets.push_back(static_cast<int>(m.polygon_indices.size()));
  }
  triangulate_polygons(m);
  return m;
}

// Two triangles per cell of a (nu x nv) parametric grid, u periodic if `wrap_u`, v
// periodic if `wrap_v`; orientation chosen by the caller's parametrisation.
std::vector<std::array<int, 3>> grid_triangles(int nu, int nv, bool wrap_u, bool wrap_v) {
  std::vector<std::array<int, 3>> f;
  const int cu = wrap_u ? nu : nu - 1, cv = wrap_v ? nv : nv - 1;
  auto id = [&](int i, int j) { return (j % nv) * nu + (i % nu); };
  for (int j = 0; j < cv; ++j) {
    for (int i = 0; i < cu; ++i) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return f;
}

}  // namespace

Mesh icosphere(double radius, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::RowVector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                       {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                       {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  for (auto& p : v) p *= radius;
  return from_lists(v, f);
}

Mesh cylinder(double radius, double height, int around, int along) {
  std::vector<Eigen::RowVector3d> v;
  for (int j = 0; j < along; ++j) {
    const double z = -height / 2 + height * j / (along - 1);
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around;
      v.push_back({radius * std::cos(a), radius * std::sin(a), z});
    }
  }
  return from_lists(v, grid_triangles(around, along, true, false));
}

Mesh torus(double R, double r, int around, int tube) {
  std::vector<Eigen::RowVector3d> v;
  for (int j = 0; j < tube; ++j) {
    const double theta = 2 * M_PI * j / tube;
    for (int i = 0; i < around; ++i) {
      const double phi = 2 * M_PI * i / around;
      const double rho = R + r * std::cos(theta);
      v.push_back({rho * std::cos(phi), rho * std::sin(phi), r * std::sin(theta)});
    }
  }
  return from_lists(v, grid_triangles(around, tube, true, true));
}

Mesh bump_plane(double half, int n, double height, double width) {
  std::vector<Eigen::RowVector3d> v;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = -half + 2 * half * i / (n - 1), y = -half + 2 * half * j / (n - 1);
      v.push_back({x, y, height * std::exp(-(x * x + y * y) / (2 * width * width))});
    }
  }
  return from_lists(v, grid_triangles(n, n, false, false));
}

}  // namespace blendmetric::testing
