// Triangle mesh data: positions and faces, no algorithms.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace blendmetric {

// N x 3 vertex positions, row-major so one vertex is contiguous in memory.
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// T x 3 vertex indices of triangles, counter-clockwise seen from outside.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A polygon mesh as read from disk. Geometry algorithms use `triangles` (polygons
// fan-triangulated); `polygon_offsets`/`polygon_indices` keep the original faces
// (compressed rows: face f is indices [offsets[f], offsets[f+1])) for rendering and
// for writing the mesh back unchanged.
struct Mesh {
  Positions vertices;
  Triangles triangles;
  std::vector<int> polygon_offsets{0};
  std::vector<int> polygon_indices;

  int num_vertices() const { return static_cast<int>(vertices.rows()); }
  int num_triangles() const { return static_cast<int>(triangles.rows()); }
  int num_polygons() const { return static_cast<int>(polygon_offsets.size()) - 1; }
};

// Builds `triangles` from the polygon lists by fanning each n-gon from its first vertex.
void triangulate_polygons(Mesh& mesh);

}  // namespace blendmetric
