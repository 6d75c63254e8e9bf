// Defects that make curvature and saliency meaningless where they occur: edges shared by
// more than two triangles, triangles of zero area, and adjacent triangles folded onto
// each other (a fold-over, usually a broken export).
#pragma once

#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

struct MeshDefects {
  int non_manifold_edges = 0;    // edges with three or more triangles
  int degenerate_triangles = 0;  // area below 1e-12 of the bounding box diagonal squared
  int folded_triangles = 0;      // triangles whose normal opposes a neighbour's (cos < -0.9)
  bool any() const { return non_manifold_edges + degenerate_triangles + folded_triangles > 0; }
};

// O(T log T). Triangles index rows of `positions`.
MeshDefects find_mesh_defects(const Positions& positions, const Triangles& triangles);

}  // namespace blendmetric
