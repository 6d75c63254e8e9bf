// Draws one face mesh: clay shading with smooth normals, an optional per-vertex scalar
// overlay (colour map, range, isolines), the original polygon edges as a wireframe, and
// landmark points. Connectivity is uploaded once; positions change per expression.
// Needs a current GL context for its whole life.
#pragma once

#include <array>
#include <vector>

#include "blendmetric/geometry/mesh.h"
#include "blendmetric/geometry/topology.h"
#include "blendmetric/render/camera.h"
#include "blendmetric/render/scalar_range.h"
#include "blendmetric/render/shader_program.h"

namespace blendmetric::render {

struct DrawStyle {
  std::array<float, 3> albedo{0.80f, 0.74f, 0.68f};  // the clay
  bool overlay = false;                              // use the scalars set by set_scalars()
  ScalarRange range;                                 // values mapped to the colour map's ends
  ColorMapKind colormap = ColorMapKind::kViridis;
  int isolines = 0;  // isoline intervals across the range; 0 = none
  bool lit = true;   // false: overlay colours exactly as the map gives them
  bool wireframe = false;
  std::array<float, 4> wire_color{0.12f, 0.12f, 0.14f, 0.55f};
  bool landmarks = false;
  float landmark_size = 5.0f;  // pixels
  std::array<float, 4> landmark_color{0.90f, 0.25f, 0.20f, 1.0f};
};

// How a mesh's display materials are drawn (Mesh::materials): which triangles and
// polygons are drawn (materials of opacity below 0.5 are not: transparent overlays), and
// per vertex an RGB colour, or -1 for the clay. The material covering most triangles is
// the skin and, with every material of its colour, takes the clay; the others their own
// colour (MTL Kd). All empty for a mesh without materials.
struct MaterialLook {
  std::vector<char> triangle_drawn, polygon_drawn;
  std::vector<float> vertex_color;  // 3 per vertex
};
MaterialLook material_look(const Mesh& mesh);

class MeshRenderer {
 public:
  MeshRenderer();
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  // Uploads connectivity: triangles for shading, the unique edges of the original
  // polygons for the wireframe (so quads show as quads). Positions come from `mesh`.
  void set_mesh(const Mesh& mesh);
  // New positions (num_vertices x 3) with the same connectivity; recomputes normals.
  void set_positions(const Positions& positions);
  // Per-vertex scalars for the overlay (num_vertices values).
  void set_scalars(const Eigen::VectorXd& values);
  void set_landmarks(const std::vector<int>& vertices);

  // Draws into the currently bound framebuffer (viewport already set).
  void draw(const Camera& camera, float aspect, const DrawStyle& style);

  int num_vertices() const { return num_vertices_; }

 private:
  ShaderProgram mesh_program_, line_program_;
  unsigned vao_ = 0, position_vbo_ = 0, normal_vbo_ = 0, scalar_vbo_ = 0, color_vbo_ = 0;
  unsigned triangle_ibo_ = 0, edge_ibo_ = 0, landmark_ibo_ = 0;
  unsigned colormap_textures_[2] = {0, 0};
  int num_vertices_ = 0, num_triangle_indices_ = 0, num_edge_indices_ = 0, num_landmarks_ = 0;
  Triangles triangles_;
  MeshTopology topology_;
  Positions normals_;
  std::vector<float> staging_;
};

}  // namespace blendmetric::render
