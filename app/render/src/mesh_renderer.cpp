#include "blendmetric/render/mesh_renderer.h"

#include <algorithm>
#include <glm/gtc/type_ptr.hpp>
#include <stdexcept>
#include <utility>

#include "blendmetric/geometry/normals.h"
#include "blendmetric/render/gl_functions.h"

namespace blendmetric::render {
namespace {

unsigned make_buffer() {
  unsigned b = 0;
  glGenBuffers(1, &b);
  return b;
}

void upload_indices(unsigned buffer, const std::vector<unsigned>& indices) {
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
               indices.data(), GL_STATIC_DRAW);
}

void set_matrices(const ShaderProgram& p, const Camera& camera, float aspect) {
  const glm::mat4 view = camera.view();
  const glm::mat4 projection = camera.projection(aspect);
  glUniformMatrix4fv(p.uniform("u_view"), 1, GL_FALSE, glm::value_ptr(view));
  glUniformMatrix4fv(p.uniform("u_projection"), 1, GL_FALSE, glm::value_ptr(projection));
}

}  // namespace

MaterialLook material_look(const Mesh& mesh) {
  MaterialLook look;
  const size_t nt = static_cast<size_t>(mesh.num_triangles());
  if (mesh.materials.empty() || mesh.triangle_material.size() != nt ||
      mesh.polygon_material.size() != static_cast<size_t>(mesh.num_polygons())) {
    return look;
  }
  const int nm = static_cast<int>(mesh.materials.size());
  auto valid = [&](int m) { return m >= 0 && m < nm; };
  // The material covering most triangles is the skin: drawn in the clay, as is any
  // material of the same colour (ICT's back of the head).
  std::vector<int> count(static_cast<size_t>(nm), 0);
  for (int m : mesh.triangle_material) {
    if (valid(m)) ++count[static_cast<size_t>(m)];
  }
  const int skin = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  const auto& skin_color = mesh.materials[static_cast<size_t>(skin)].color;
  auto drawn = [&](int m) {
    return !valid(m) || mesh.materials[static_cast<size_t>(m)].opacity >= 0.5;
  };
  look.triangle_drawn.resize(nt);
  for (size_t t = 0; t < nt; ++t) look.triangle_drawn[t] = drawn(mesh.triangle_material[t]) ? 1 : 0;
  look.polygon_drawn.resize(mesh.polygon_material.size());
  for (size_t f = 0; f < mesh.polygon_material.size(); ++f)
    look.polygon_drawn[f] = drawn(mesh.polygon_material[f]) ? 1 : 0;
  look.vertex_color.assign(3 * static_cast<size_t>(mesh.num_vertices()), -1.0f);
  for (size_t t = 0; t < nt; ++t) {
    const int m = mesh.triangle_material[t];
    if (!valid(m) || m == skin) continue;
    const auto& c = mesh.materials[static_cast<size_t>(m)].color;
    if (!c || c == skin_color) continue;
    for (int k = 0; k < 3; ++k) {
      const size_t v = static_cast<size_t>(mesh.triangles(static_cast<Eigen::Index>(t), k));
      for (int ch = 0; ch < 3; ++ch)
        look.vertex_color[3 * v + static_cast<size_t>(ch)] =
            static_cast<float>((*c)[static_cast<size_t>(ch)]);
    }
  }
  return look;
}

MeshRenderer::MeshRenderer()
    : mesh_program_("mesh.vert", "mesh.frag"), line_program_("lines.vert", "lines.frag") {
  glGenVertexArrays(1, &vao_);
  position_vbo_ = make_buffer();
  normal_vbo_ = make_buffer();
  scalar_vbo_ = make_buffer();
  color_vbo_ = make_buffer();
  triangle_ibo_ = make_buffer();
  edge_ibo_ = make_buffer();
  landmark_ibo_ = make_buffer();
  glGenTextures(2, colormap_textures_);
  for (int m = 0; m < 2; ++m) {
    const std::string texels = colormap_texels(static_cast<ColorMapKind>(m));
    glBindTexture(GL_TEXTURE_2D, colormap_textures_[m]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, position_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, normal_vbo_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, scalar_vbo_);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, color_vbo_);
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glVertexAttrib3f(3, -1.0f, -1.0f, -1.0f);  // no material colours: the clay everywhere
  glBindVertexArray(0);
}

MeshRenderer::~MeshRenderer() {
  const unsigned buffers[] = {position_vbo_, normal_vbo_, scalar_vbo_,  color_vbo_,
                              triangle_ibo_, edge_ibo_,   landmark_ibo_};
  glDeleteBuffers(7, buffers);
  glDeleteTextures(2, colormap_textures_);
  glDeleteVertexArrays(1, &vao_);
}

void MeshRenderer::set_mesh(const Mesh& mesh) {
  num_vertices_ = mesh.num_vertices();
  triangles_ = mesh.triangles;
  topology_ = build_topology(triangles_, num_vertices_);
  const MaterialLook look = material_look(mesh);
  std::vector<unsigned> tris;
  tris.reserve(static_cast<size_t>(triangles_.size()));
  for (Eigen::Index t = 0; t < triangles_.rows(); ++t) {
    if (!look.triangle_drawn.empty() && !look.triangle_drawn[static_cast<size_t>(t)]) continue;
    for (int c = 0; c < 3; ++c) tris.push_back(static_cast<unsigned>(triangles_(t, c)));
  }
  num_triangle_indices_ = static_cast<int>(tris.size());
  glBindVertexArray(vao_);
  upload_indices(triangle_ibo_, tris);
  if (look.vertex_color.empty()) {
    glDisableVertexAttribArray(3);
  } else {
    glBindBuffer(GL_ARRAY_BUFFER, color_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(look.vertex_color.size() * sizeof(float)),
                 look.vertex_color.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(3);
  }

  // Unique polygon edges: the faces as modelled, not the fan triangulation.
  std::vector<std::pair<unsigned, unsigned>> edges;
  for (int f = 0; f < mesh.num_polygons(); ++f) {
    if (!look.polygon_drawn.empty() && !look.polygon_drawn[static_cast<size_t>(f)]) continue;
    const int a = mesh.polygon_offsets[static_cast<size_t>(f)],
              b = mesh.polygon_offsets[static_cast<size_t>(f) + 1];
    for (int i = a; i < b; ++i) {
      unsigned u = static_cast<unsigned>(mesh.polygon_indices[static_cast<size_t>(i)]);
      unsigned v =
          static_cast<unsigned>(mesh.polygon_indices[static_cast<size_t>(i + 1 < b ? i + 1 : a)]);
      edges.emplace_back(std::min(u, v), std::max(u, v));
    }
  }
  if (mesh.num_polygons() == 0) {
    for (Eigen::Index t = 0; t < triangles_.rows(); ++t) {
      for (int c = 0; c < 3; ++c) {
        unsigned u = static_cast<unsigned>(triangles_(t, c)),
                 v = static_cast<unsigned>(triangles_(t, (c + 1) % 3));
        edges.emplace_back(std::min(u, v), std::max(u, v));
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<unsigned> edge_indices;
  edge_indices.reserve(edges.size() * 2);
  for (const auto& [u, v] : edges) {
    edge_indices.push_back(u);
    edge_indices.push_back(v);
  }
  num_edge_indices_ = static_cast<int>(edge_indices.size());
  upload_indices(edge_ibo_, edge_indices);
  glBindVertexArray(0);

  std::vector<float> zeros(static_cast<size_t>(num_vertices_), 0.0f);
  glBindBuffer(GL_ARRAY_BUFFER, scalar_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(zeros.size() * sizeof(float)), zeros.data(),
               GL_DYNAMIC_DRAW);
  num_landmarks_ = 0;
  set_positions(mesh.vertices);
}

void MeshRenderer::set_positions(const Positions& positions) {
  if (positions.rows() != num_vertices_)
    throw std::invalid_argument("set_positions: vertex count differs from the mesh");
  vertex_normals(positions, triangles_, topology_, normals_);
  staging_.resize(static_cast<size_t>(num_vertices_) * 3);
  const GLsizeiptr bytes = static_cast<GLsizeiptr>(staging_.size() * sizeof(float));
  std::transform(positions.data(), positions.data() + positions.size(), staging_.begin(),
                 [](double x) { return static_cast<float>(x); });
  glBindBuffer(GL_ARRAY_BUFFER, position_vbo_);
  glBufferData(GL_ARRAY_BUFFER, bytes, staging_.data(), GL_DYNAMIC_DRAW);
  std::transform(normals_.data(), normals_.data() + normals_.size(), staging_.begin(),
                 [](double x) { return static_cast<float>(x); });
  glBindBuffer(GL_ARRAY_BUFFER, normal_vbo_);
  glBufferData(GL_ARRAY_BUFFER, bytes, staging_.data(), GL_DYNAMIC_DRAW);
}

void MeshRenderer::set_scalars(const Eigen::VectorXd& values) {
  if (values.size() != num_vertices_)
    throw std::invalid_argument("set_scalars: one value per vertex expected");
  staging_.resize(static_cast<size_t>(num_vertices_));
  for (int i = 0; i < num_vertices_; ++i)
    staging_[static_cast<size_t>(i)] = static_cast<float>(values[i]);
  glBindBuffer(GL_ARRAY_BUFFER, scalar_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(num_vertices_ * sizeof(float)),
               staging_.data(), GL_DYNAMIC_DRAW);
}

void MeshRenderer::set_landmarks(const std::vector<int>& vertices) {
  std::vector<unsigned> idx(vertices.begin(), vertices.end());
  glBindVertexArray(vao_);
  upload_indices(landmark_ibo_, idx);
  glBindVertexArray(0);
  num_landmarks_ = static_cast<int>(idx.size());
}

void MeshRenderer::draw(const Camera& camera, float aspect, const DrawStyle& style) {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glBindVertexArray(vao_);

  mesh_program_.use();
  set_matrices(mesh_program_, camera, aspect);
  glUniform3f(mesh_program_.uniform("u_albedo"), style.albedo[0], style.albedo[1], style.albedo[2]);
  glUniform1i(mesh_program_.uniform("u_use_scalar"), style.overlay ? 1 : 0);
  glUniform2f(mesh_program_.uniform("u_scalar_range"), static_cast<float>(style.range.min),
              static_cast<float>(style.range.max));
  glUniform1f(mesh_program_.uniform("u_isolines"), static_cast<float>(std::max(0, style.isolines)));
  glUniform1i(mesh_program_.uniform("u_lit"), style.lit ? 1 : 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D,
                colormap_textures_[style.colormap == ColorMapKind::kViridis ? 0 : 1]);
  glUniform1i(mesh_program_.uniform("u_colormap"), 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangle_ibo_);
  glDrawElements(GL_TRIANGLES, num_triangle_indices_, GL_UNSIGNED_INT, nullptr);

  if (style.wireframe || (style.landmarks && num_landmarks_ > 0)) {
    line_program_.use();
    set_matrices(line_program_, camera, aspect);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    if (style.wireframe) {
      glUniform1f(line_program_.uniform("u_depth_bias"), 2e-4f);
      glUniform1i(line_program_.uniform("u_round_points"), 0);
      glUniform4f(line_program_.uniform("u_color"), style.wire_color[0], style.wire_color[1],
                  style.wire_color[2], style.wire_color[3]);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, edge_ibo_);
      glDrawElements(GL_LINES, num_edge_indices_, GL_UNSIGNED_INT, nullptr);
    }
    if (style.landmarks && num_landmarks_ > 0) {
      glEnable(GL_PROGRAM_POINT_SIZE);
      glUniform1f(line_program_.uniform("u_depth_bias"), 1e-3f);
      glUniform1f(line_program_.uniform("u_point_size"), style.landmark_size);
      glUniform1i(line_program_.uniform("u_round_points"), 1);
      glUniform4f(line_program_.uniform("u_color"), style.landmark_color[0],
                  style.landmark_color[1], style.landmark_color[2], style.landmark_color[3]);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, landmark_ibo_);
      glDrawElements(GL_POINTS, num_landmarks_, GL_UNSIGNED_INT, nullptr);
      glDisable(GL_PROGRAM_POINT_SIZE);
    }
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
}

}  // namespace blendmetric::render
