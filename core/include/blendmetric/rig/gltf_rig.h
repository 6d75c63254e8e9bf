// Rigs from glTF 2.0 files (.gltf with its buffers, or .glb), read with tinygltf: the
// interchange format of three.js, Blender, Ready Player Me / VRM avatars and game engines.
//
// The neutral is the mesh's base positions and each morph target a target, named from
// mesh.extras.targetNames (the three.js and Blender convention; else target_<k>, with a
// note). The primitives of the mesh, and every other mesh whose target names are all
// among its own (teeth, eyes, tongue sharing the face's shapes), form one rig, with each
// node's world transform applied (skinned meshes in bind pose: their node transform is
// ignored, as glTF specifies). Accessors may be sparse, normalised integers (mesh
// quantisation) or floats; every offset, count and index is checked against its buffer.
// Draco- or meshopt-compressed meshes are refused with a message saying so.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct GltfRigOptions {
  std::string mesh;  // the main mesh by name; empty: the one with the most targets
};

// A mesh of the file that has morph targets.
struct GltfMeshCandidate {
  std::string name;
  int targets = 0;
  int vertices = 0;   // over its primitives, one instance
  int instances = 0;  // nodes showing it in the scene
};

// The meshes with morph targets, in file order (for `info` and for choosing --mesh).
std::vector<GltfMeshCandidate> gltf_mesh_candidates(const std::filesystem::path& file);

// Loads the rig. Box constraint; feature region = the main mesh's vertices when other
// meshes are joined. Rig::gltf_source names the file and mesh, for write_gltf_pose.
// Throws InputError naming the file and what is wrong.
Rig load_gltf_rig(const std::filesystem::path& file, const GltfRigOptions& options = {});

// The same from a file's bytes (for fuzzing and tests): buffers must be in the file (GLB
// or data: URIs); Rig::gltf_file stays empty.
Rig parse_gltf_rig(const std::string& bytes, const std::string& source,
                   const GltfRigOptions& options = {});

// True for a path ending in .gltf or .glb (any case).
bool is_gltf_file(const std::filesystem::path& path);

}  // namespace blendmetric
