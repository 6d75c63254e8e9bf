// Reading and writing meshes.
//
// Wavefront OBJ is read by a strict parser of our own rather than OpenMesh's reader:
// OpenMesh reports no line numbers and, on a non-manifold face, silently duplicates
// vertices, which would break the vertex correspondence that morph targets rely on.
// Other formats OpenMesh knows (PLY, OFF, STL) are read through OpenMesh.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

// Parses OBJ text: `v` (first three coordinates), `f` with `i`, `i/t`, `i//n`, `i/t/n`
// and negative (relative) indices, triangles/quads/n-gons, and `usemtl` groups (names
// into Mesh::materials, per polygon in polygon_material); texture coordinates, normals
// and groups are ignored. Throws InputError "<file>:<line>: ..." on
// malformed numbers, non-finite coordinates, faces with fewer than 3 or out-of-range
// indices, and on a mesh without vertices or faces.
Mesh parse_obj(const std::string& text, const std::string& file_name);

// Reads the diffuse colours (Kd) and opacities (d, or Tr = 1 - d) of MTL text into the
// `materials` of the same names. Appearance only: unknown and malformed lines are
// skipped, values clamped to [0, 1].
void read_mtl_colors(const std::string& mtl_text, std::vector<MeshMaterial>& materials);

// Reads a mesh file: .obj with parse_obj (and the colours of its `mtllib` when that file
// is in the OBJ's folder), anything else through OpenMesh. A name without an extension
// or a path that is not a regular file (a pipe, /dev/stdin, /dev/fd/N) is read to its end
// as OBJ text.
Mesh read_mesh(const std::filesystem::path& path);

// Writes the mesh as OBJ with its original polygons (vertex positions `positions`,
// which default to mesh.vertices), atomically.
void write_obj(const std::filesystem::path& path, const Mesh& mesh);
void write_obj(const std::filesystem::path& path, const Mesh& mesh, const Positions& positions);

}  // namespace blendmetric
