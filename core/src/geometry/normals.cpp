#include "blendmetric/geometry/normals.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace blendmetric {
namespace {

// Twice the area times the unit normal of triangle t (right-hand rule).
Eigen::RowVector3d area_normal(const Positions& V, const Triangles& F, Eigen::Index t) {
  const Eigen::RowVector3d a = V.row(F(t, 0));
  return (V.row(F(t, 1)) - a).cross(V.row(F(t, 2)) - a);
}

// v / |v|, or zero when |v| is zero or not finite.
Eigen::RowVector3d safe_normalized(const Eigen::RowVector3d& v) {
  const double n = v.norm();
  return n > 0 && std::isfinite(n) ? Eigen::RowVector3d(v / n) : Eigen::RowVector3d::Zero();
}

}  // namespace

void face_normals(const Positions& V, const Triangles& F, Positions& N) {
  N.resize(F.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) N.row(t) = safe_normalized(area_normal(V, F, t));
}

void vertex_normals(const Positions& V, const Triangles& F, const MeshTopology& topo,
                    Positions& N) {
  if (topo.num_vertices != V.rows() ||
      topo.vertex_edge_offsets.size() != static_cast<size_t>(V.rows()) + 1) {
    throw std::invalid_argument("vertex_normals: topology built for another mesh");
  }
  N.setZero(V.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::RowVector3d n = area_normal(V, F, t);
    for (int k = 0; k < 3; ++k) N.row(F(t, k)) += n;
  }
  // Vertices whose weighted sum vanished borrow their neighbours' sums; read from a
  // copy so the result does not depend on the order vertices are visited in.
  std::vector<int> orphans;
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    if (!(N.row(v).squaredNorm() > 0)) orphans.push_back(static_cast<int>(v));
  }
  if (!orphans.empty()) {
    const Positions sums = N;
    for (const int v : orphans) {
      Eigen::RowVector3d n = Eigen::RowVector3d::Zero();
      for (int i = topo.vertex_edge_offsets[v]; i < topo.vertex_edge_offsets[v + 1]; ++i) {
        const auto& e = topo.edges[topo.vertex_edges[i]];
        n += sums.row(e[0] == v ? e[1] : e[0]);
      }
      N.row(v) = n;
    }
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) N.row(v) = safe_normalized(N.row(v));
}

}  // namespace blendmetric
