// Edge connectivity of a triangle mesh, shared by every expression of a rig (the
// blend changes positions, never connectivity).
#pragma once

#include <array>
#include <vector>

#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

struct MeshTopology {
  int num_vertices = 0;
  // Unique undirected edges, edges[e] = {a, b} with a < b.
  std::vector<std::array<int, 2>> edges;
  // The two triangles beside edge e; second is -1 on a boundary edge. An edge shared
  // by more than two triangles (non-manifold) is stored with -1 too, so it is treated
  // as a crease-free boundary instead of producing a meaningless dihedral angle.
  std::vector<std::array<int, 2>> edge_triangles;
  // Vertex -> incident edges and vertex -> incident triangles, compressed rows.
  std::vector<int> vertex_edge_offsets, vertex_edges;
  std::vector<int> vertex_triangle_offsets, vertex_triangles;
};

// Builds the topology in O(T log T). Input: triangles indexing [0, num_vertices).
MeshTopology build_topology(const Triangles& triangles, int num_vertices);

}  // namespace blendmetric
