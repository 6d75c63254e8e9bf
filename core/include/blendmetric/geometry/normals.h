// Face and vertex normals of a triangle mesh.
#pragma once

#include "blendmetric/geometry/mesh.h"
#include "blendmetric/geometry/topology.h"

namespace blendmetric {

// Unit normals of the triangles, oriented by the counter-clockwise corner order
// (right-hand rule), so outward for an outward-oriented mesh.
//
// Inputs:
//   V  N x 3 vertex positions (any length unit)
//   F  T x 3 triangle corner indices into V
// Outputs:
//   N  T x 3 unit normals (dimensionless); a degenerate (zero-area) triangle gets the
//      zero vector, never NaN. N is resized only when its size differs.
void face_normals(const Positions& V, const Triangles& F, Positions& N);

// Area-weighted unit vertex normals: the normalised sum of the incident triangles'
// normals, each weighted by the triangle's area.
//
// Inputs:
//   V     N x 3 vertex positions (any length unit)
//   F     T x 3 triangle corner indices into V
//   topo  build_topology(F, N)
// Outputs:
//   N     N x 3 unit normals (dimensionless). Fallback where the weighted sum is zero
//         (every incident triangle degenerate, or the incident normals cancel): the
//         normalised sum of the area-weighted sums of the edge neighbours. Where that is
//         zero too (an isolated vertex, a vertex in an all-degenerate patch) the normal
//         is (0, 0, 0), never NaN; test squaredNorm() == 0 to detect it.
// Throws std::invalid_argument if topo has another vertex count than V.
void vertex_normals(const Positions& V, const Triangles& F, const MeshTopology& topo, Positions& N);

}  // namespace blendmetric
