// glTF files written with tinygltf for tests, independently of the product's own writer:
// a rig's neutral and targets in the layouts real exporters use.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace tinygltf {
class Model;
}

namespace blendmetric::testing {

struct GltfLayout {
  // Split the triangles into two primitives, each with its own copy of the vertices it
  // uses (as exporters do at material borders): the shared ones become seam duplicates.
  bool two_primitives = false;
  // Store positions in a node's local frame under this translation, rotation (about z,
  // radians) and uniform scale; the loader must apply them.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rotation_z = 0, scale = 1;
  bool sparse_first_target = false;       // target 0 as a sparse accessor (non-zero rows only)
  bool normalized_second_target = false;  // target 1 as normalised shorts (|delta| <= 1)
  bool names = true;                      // extras.targetNames
  bool skinned = false;  // the node has a skin: glTF draws it in bind pose, ignoring the node's TRS
  std::string mesh_name = "face";
  // Further meshes, each on its own untransformed node (teeth, eyes); their vertices
  // follow the main mesh's, mapped in GltfFile::extra_source_vertex.
  std::vector<std::pair<std::string, Rig>> extra_meshes;
};

// The file's vertex k is rig vertex source_vertex[k].
struct GltfFile {
  std::string bytes;  // a .glb
  std::vector<int> source_vertex;
  std::vector<std::vector<int>> extra_source_vertex;  // per extra mesh
};

GltfFile write_rig_glb(const Rig& rig, const GltfLayout& layout = {});

}  // namespace blendmetric::testing
