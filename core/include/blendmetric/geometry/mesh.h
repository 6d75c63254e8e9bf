// Triangle mesh data: positions and faces, no algorithms.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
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
// How a part of a mesh looks (an OBJ `usemtl` group and its MTL entry): only for
// display, never for geometry.
struct MeshMaterial {
  std::string name;
  std::optional<std::array<double, 3>> color;  // diffuse RGB in [0, 1] (MTL Kd), if given
  double opacity = 1;                          // MTL d (or 1 - Tr); below 0.5 not drawn
};

struct Mesh {
  Positions vertices;
  Triangles triangles;
  std::vector<int> polygon_offsets{0};
  std::vector<int> polygon_indices;
  // Display materials: per polygon an index into `materials` (or -1), and the same per
  // triangle (filled by triangulate_polygons). Both empty for a mesh without materials.
  std::vector<MeshMaterial> materials;
  std::vector<int> polygon_material;
  std::vector<int> triangle_material;

  int num_vertices() const { return static_cast<int>(vertices.rows()); }
  int num_triangles() const { return static_cast<int>(triangles.rows()); }
  int num_polygons() const { return static_cast<int>(polygon_offsets.size()) - 1; }
};

// Builds `triangles` (and `triangle_material`) from the polygon lists by fanning each
// n-gon from its first vertex.
void triangulate_polygons(Mesh& mesh);

}  // namespace blendmetric
