#include "blendmetric/geometry/vertex_welding.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace blendmetric {
namespace {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    return static_cast<size_t>((k.x * 73856093) ^ (k.y * 19349663) ^ (k.z * 83492791));
  }
};

}  // namespace

std::vector<int> coincident_vertices(const Positions& neutral, const Eigen::MatrixXd& deltas,
                                     double tolerance) {
  const Eigen::Index n = neutral.rows();
  std::vector<int> rep(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) rep[static_cast<size_t>(i)] = static_cast<int>(i);
  if (n == 0 || !(tolerance > 0)) return rep;
  const double cell = 2 * tolerance;
  auto key_of = [&](Eigen::Index i, int dx, int dy, int dz) {
    return CellKey{static_cast<std::int64_t>(std::floor(neutral(i, 0) / cell)) + dx,
                   static_cast<std::int64_t>(std::floor(neutral(i, 1) / cell)) + dy,
                   static_cast<std::int64_t>(std::floor(neutral(i, 2) / cell)) + dz};
  };
  auto same_motion = [&](Eigen::Index i, Eigen::Index j) {
    for (int c = 0; c < 3; ++c) {
      if (deltas.cols() > 0 &&
          (deltas.row(3 * i + c) - deltas.row(3 * j + c)).cwiseAbs().maxCoeff() > tolerance)
        return false;
    }
    return true;
  };
  // Only surface vertices (class representatives) are in the grid.
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
  grid.reserve(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!neutral.row(i).allFinite()) continue;
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find(key_of(i, dx, dy, dz));
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if ((neutral.row(i) - neutral.row(j)).norm() <= tolerance && same_motion(i, j)) {
              found = j;
              break;
            }
          }
        }
      }
    }
    if (found >= 0) {
      rep[static_cast<size_t>(i)] = found;
    } else {
      grid[key_of(i, 0, 0, 0)].push_back(static_cast<int>(i));
    }
  }
  return rep;
}

Triangles weld_triangles(const Triangles& triangles, const std::vector<int>& surface_vertex) {
  if (surface_vertex.empty()) return triangles;
  Triangles out(triangles.rows(), 3);
  Eigen::Index m = 0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const int a = surface_vertex[static_cast<size_t>(triangles(t, 0))];
    const int b = surface_vertex[static_cast<size_t>(triangles(t, 1))];
    const int c = surface_vertex[static_cast<size_t>(triangles(t, 2))];
    if (a == b || b == c || a == c) continue;
    out.row(m++) << a, b, c;
  }
  out.conservativeResize(m, 3);
  return out;
}

int welded_count(const std::vector<int>& surface_vertex) {
  int count = 0;
  for (size_t i = 0; i < surface_vertex.size(); ++i)
    count += surface_vertex[i] != static_cast<int>(i);
  return count;
}

}  // namespace blendmetric
