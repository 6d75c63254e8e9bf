// Results back into animators' tools as glTF 2.0: a pose, or an expression set as an
// animation, that opens in Blender, three.js or a game engine.
//
// For a rig read from glTF (Rig::gltf_file) the output is that file with only the
// morph-target weights changed: the rig's meshes get the weights as their default
// weights (mesh.weights, matched by target name), and an animation is added; materials,
// skins, textures and the rest are as they were (images kept where the file holds them;
// external image files are referenced by their original relative paths). For any other
// rig it is a new file: the neutral with every target as a morph target, named in
// mesh.extras.targetNames. Written atomically; ".glb" gives the binary form, ".gltf" JSON
// with embedded buffers.
#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "blendmetric/rig/expression_set.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

// The rig posed with `weights` (num_targets entries) as its default weights.
void write_gltf_pose(const Rig& rig, const Eigen::VectorXd& weights,
                     const std::filesystem::path& out);

// The expression set as an animation "expressions": one keyframe per row,
// `seconds_per_row` apart, linearly interpolated; the default weights are the first row.
void write_gltf_animation(const Rig& rig, const ExpressionSet& set, double seconds_per_row,
                          const std::filesystem::path& out);

}  // namespace blendmetric
