#include "blendmetric/geometry/mean_curvature.h"

#include <Eigen/Geometry>
#include <cmath>

namespace blendmetric {

void cotan_mean_curvature(const Positions& V, const Triangles& F, const MeshTopology& topo,
                          const Positions& N, Eigen::VectorXd& H, std::vector<int>* boundary) {
  const Eigen::Index nv = V.rows();
  Positions lap = Positions::Zero(nv, 3);
  Eigen::VectorXd area = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int i[3] = {F(t, 0), F(t, 1), F(t, 2)};
    const Eigen::RowVector3d p[3] = {V.row(i[0]), V.row(i[1]), V.row(i[2])};
    const double a2 = (p[1] - p[0]).cross(p[2] - p[0]).norm();  // twice the area
    if (!(a2 > 1e-300)) continue;
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k weighs the opposite edge (k+1, k+2): cot = u.w / |u x w|.
      const Eigen::RowVector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double cot = u.dot(w) / a2;
      const int b = i[(k + 1) % 3], c = i[(k + 2) % 3];
      const Eigen::RowVector3d d = cot * (p[(k + 2) % 3] - p[(k + 1) % 3]);
      lap.row(b) += d;
      lap.row(c) -= d;
      area[i[k]] += a2 / 6.0;
    }
  }
  std::vector<char> on_boundary(static_cast<size_t>(nv), 0);
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    if (topo.edge_triangles[e][1] < 0)
      on_boundary[topo.edges[e][0]] = on_boundary[topo.edges[e][1]] = 1;
  }
  H.resize(nv);
  if (boundary) boundary->clear();
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (on_boundary[v] || !(area[v] > 0)) {
      H[v] = 0;
      if (boundary) boundary->push_back(static_cast<int>(v));
      continue;
    }
    // lap = sum_j (cot a + cot b)(x_j - x_v) = 2A (L x) ~ -4 A H n.
    const double h = -lap.row(v).dot(N.row(v)) / (4.0 * area[v]);
    H[v] = std::isfinite(h) ? h : 0.0;
  }
}

}  // namespace blendmetric
