// The fields of rig.json that describe a rig beyond its meshes and target names: the
// weight constraint, the feature region, explicit landmarks and the rig's own face
// regions. save_rig writes them into rig.json and write_gltf_pose / write_gltf_animation
// into a new glTF file (its mesh's extras.blendmetric); loading either applies them, so
// a rig Blendmetric wrote loads back as the same rig (internal to core).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric::detail {

// {"constraint": ..., "feature_region": ..., "landmarks": ..., "regions": {...}}, the
// vertex sets as inclusive [first, last] runs; the empty ones left out.
nlohmann::json rig_description(const Rig& rig);

// Applies those of the four fields `j` holds to `rig` (sized already: the vertex sets
// are checked against its vertex count); the others are left as they are. Throws
// InputError "field 'x': why" without a file (the caller names the file).
void apply_rig_description(const nlohmann::json& j, Rig& rig);

// Vertex indices and [first, last] runs as rig.json writes them, sorted and unique;
// InputError naming `field` for anything else or an index outside [0, num_vertices).
std::vector<int> vertex_set_from_json(const nlohmann::json& j, int num_vertices,
                                      const std::string& field);

}  // namespace blendmetric::detail
