// Seam duplicates: mesh files split a vertex wherever its UVs or normals differ (glTF
// always does, OBJ exports often), so one point of the surface is several vertices and
// the triangles on either side of a seam do not share it. Curvature, saliency and normals
// then see a cut along every seam. Welding finds the vertices that are one surface vertex.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

// Vertices within `tolerance` (same units as the positions) of each other in `neutral`
// and whose target deltas (3N x n, row 3i+c; may have no columns) also agree within
// `tolerance`, are one surface vertex. Returns per vertex the lowest index of its class
// (the vertex itself when it is alone). Expected O(N n) with a hash grid.
std::vector<int> coincident_vertices(const Positions& neutral, const Eigen::MatrixXd& deltas,
                                     double tolerance);

// The triangles with each index replaced by its surface vertex; triangles left with two
// corners on one surface vertex are dropped.
Triangles weld_triangles(const Triangles& triangles, const std::vector<int>& surface_vertex);

// Count of vertices that are not their own surface vertex (welded into another).
int welded_count(const std::vector<int>& surface_vertex);

}  // namespace blendmetric
