#include "blendmetric/geometry/topology.h"

#include <algorithm>
#include <cstdint>

namespace blendmetric {
namespace {

// Turns (key, value) pairs into compressed rows indexed by key.
void build_rows(int num_keys, const std::vector<std::array<int, 2>>& pairs,
                std::vector<int>& offsets, std::vector<int>& values) {
  offsets.assign(num_keys + 1, 0);
  for (const auto& p : pairs) ++offsets[p[0] + 1];
  for (int i = 0; i < num_keys; ++i) offsets[i + 1] += offsets[i];
  values.resize(pairs.size());
  std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
  for (const auto& p : pairs) values[cursor[p[0]]++] = p[1];
}

}  // namespace

MeshTopology build_topology(const Triangles& triangles, int num_vertices) {
  MeshTopology topo;
  topo.num_vertices = num_vertices;
  const int nt = static_cast<int>(triangles.rows());

  // Half-edge records (min, max, triangle) sorted so equal edges are adjacent.
  struct HalfEdge {
    std::int64_t key;
    int triangle;
  };
  std::vector<HalfEdge> half;
  half.reserve(3 * static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      int a = triangles(t, k), b = triangles(t, (k + 1) % 3);
      if (a == b) continue;  // degenerate corner: no edge
      if (a > b) std::swap(a, b);
      half.push_back({static_cast<std::int64_t>(a) * num_vertices + b, t});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });

  std::vector<std::array<int, 2>> vertex_edge_pairs;
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    const int a = static_cast<int>(half[i].key / num_vertices);
    const int b = static_cast<int>(half[i].key % num_vertices);
    const int e = static_cast<int>(topo.edges.size());
    topo.edges.push_back({a, b});
    const bool manifold_interior = (j - i) == 2 && half[i].triangle != half[i + 1].triangle;
    topo.edge_triangles.push_back(
        {half[i].triangle, manifold_interior ? half[i + 1].triangle : -1});
    vertex_edge_pairs.push_back({a, e});
    vertex_edge_pairs.push_back({b, e});
    i = j;
  }
  build_rows(num_vertices, vertex_edge_pairs, topo.vertex_edge_offsets, topo.vertex_edges);

  std::vector<std::array<int, 2>> vertex_triangle_pairs;
  vertex_triangle_pairs.reserve(3 * static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) vertex_triangle_pairs.push_back({triangles(t, k), t});
  }
  build_rows(num_vertices, vertex_triangle_pairs, topo.vertex_triangle_offsets,
             topo.vertex_triangles);
  return topo;
}

}  // namespace blendmetric
