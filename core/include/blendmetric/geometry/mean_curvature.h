// Mean curvature from the cotangent Laplacian (Meyer et al. 2003), the cheap
// per-vertex estimate that mesh saliency smooths: Lee et al. 2005 also fed their
// centre-surround operator a local estimator (Taubin's), not the ball tensor of Eq. 2.
#pragma once

#include <vector>

#include "blendmetric/geometry/topology.h"

namespace blendmetric {

// Inputs: positions V (N x 3), triangles F, their topology, unit vertex normals N.
// Output: H (N) with H = -1/2 (L x) . n, where L x = 1/(2A) sum_j (cot a + cot b)(x_j - x)
// and A is the barycentric area (a third of the incident triangle areas); 1/length
// units, positive on convex surfaces with outward normals (a sphere of radius R gives
// 1/R). The Laplacian is meaningless on the boundary: vertices on a boundary edge (and
// isolated vertices) get 0 and are listed in `boundary` (sorted) when it is given, so
// the caller can fill them from another estimator. Degenerate triangles contribute
// nothing; the result is always finite.
void cotan_mean_curvature(const Positions& V, const Triangles& F, const MeshTopology& topo,
                          const Positions& N, Eigen::VectorXd& H,
                          std::vector<int>* boundary = nullptr);

}  // namespace blendmetric
