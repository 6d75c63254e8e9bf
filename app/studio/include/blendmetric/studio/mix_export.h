// The current mix back into an animator's tool: the face the weights blend, as an OBJ
// (the rig's polygons at the blended positions) or as glTF (the rig posed with the
// weights; gltf_export.h), chosen by the file's extension.
#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "blendmetric/rig/rig.h"

namespace blendmetric::studio {

// Writes `rig` blended with `weights` (num_targets entries) to `path` atomically: ".obj"
// the blended face, ".gltf"/".glb" the posed rig. InputError for another extension.
void export_mix(const Rig& rig, const Eigen::VectorXd& weights, const std::filesystem::path& path);

}  // namespace blendmetric::studio
