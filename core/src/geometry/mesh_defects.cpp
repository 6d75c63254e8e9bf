#include "blendmetric/geometry/mesh_defects.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <vector>

namespace blendmetric {

MeshDefects find_mesh_defects(const Positions& v, const Triangles& t) {
  MeshDefects d;
  const Eigen::Index nt = t.rows();
  if (nt == 0 || v.rows() == 0) return d;
  const double diag = (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
  std::vector<Eigen::RowVector3d> normal(static_cast<size_t>(nt));
  std::vector<char> degenerate(static_cast<size_t>(nt), 0);
  for (Eigen::Index i = 0; i < nt; ++i) {
    const Eigen::RowVector3d n =
        (v.row(t(i, 1)) - v.row(t(i, 0))).cross(v.row(t(i, 2)) - v.row(t(i, 0)));
    const double twice_area = n.norm();
    if (!(twice_area > 2e-12 * diag * diag)) {
      degenerate[static_cast<size_t>(i)] = 1;
      ++d.degenerate_triangles;
      normal[static_cast<size_t>(i)].setZero();
    } else {
      normal[static_cast<size_t>(i)] = n / twice_area;
    }
  }
  // Undirected edges with their triangle, sorted so an edge's triangles are adjacent.
  std::vector<std::array<int, 3>> edges;
  edges.reserve(static_cast<size_t>(3 * nt));
  for (Eigen::Index i = 0; i < nt; ++i) {
    for (int k = 0; k < 3; ++k) {
      const int a = t(i, k), b = t(i, (k + 1) % 3);
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(i)});
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<char> folded(static_cast<size_t>(nt), 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
    if (j - i > 2) ++d.non_manifold_edges;
    if (j - i == 2) {
      const int a = edges[i][2], b = edges[i + 1][2];
      if (!degenerate[static_cast<size_t>(a)] && !degenerate[static_cast<size_t>(b)] &&
          normal[static_cast<size_t>(a)].dot(normal[static_cast<size_t>(b)]) < -0.9) {
        folded[static_cast<size_t>(a)] = folded[static_cast<size_t>(b)] = 1;
      }
    }
    i = j;
  }
  for (char f : folded) d.folded_triangles += f;
  return d;
}

}  // namespace blendmetric
