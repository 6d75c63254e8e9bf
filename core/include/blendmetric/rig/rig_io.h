// Loading and saving rigs.
//
// On disk a rig is a folder with `rig.json`:
//   {
//     "format": "blendmetric-rig", "version": 1, "name": "my-face",
//     "neutral": "neutral.obj",
//     "targets": [{"name": "happy", "file": "happy.obj"}, ...],
//     "constraint": "simplex" | "box",
//     "feature_region": [[first, last], ...],   // optional inclusive vertex ranges
//     "landmarks": [i, j, ...]                   // optional explicit landmark vertices
//   }
// or, for targets derived from another rig:
//   { "format": "blendmetric-rig", "version": 1, "base": "../ict-facekit",
//     "derive": "facs-emotions" | "my-preset.json", ... }
// or for a glTF file: { "format": "blendmetric-rig", "version": 1, "gltf": "avatar.glb",
//     "mesh": "Head" (optional), "constraint": ..., "feature_region": ..., ... }
// Paths are relative to the rig folder. An ICT-FaceKit folder (holding
// `FaceXModel/generic_neutral_mesh.obj`, or that folder itself) loads as it is.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct RigLoadOptions {
  std::string mesh;  // glTF: the mesh to take (by name) when the file has several
  // ICT-FaceKit: coefficients c_0, c_1, ... of its identity modes (identity000.obj, ...),
  // making another person: neutral + sum_i c_i (identity_i - neutral), the expression
  // deltas added on top unchanged (as ICT-FaceKit defines it; c_i ~ N(0, 1) is a
  // plausible person). Empty: the generic neutral. Refused for any other rig.
  std::vector<double> identity;
};

// Loads a rig from a folder, its rig.json, an ICT-FaceKit folder, a glTF 2.0 file
// (.gltf/.glb; gltf_rig.h), or the name "sample-face" (the built-in face), and finds its
// seams (weld_seams). Throws InputError naming the file and field.
Rig load_rig(const std::filesystem::path& path, const RigLoadOptions& options = {});

// Loads an ICT-FaceKit folder: 53 ARKit-named targets, box constraint, feature region
// = the face area (vertices 0-9408); with `identity`, another person (RigLoadOptions).
// Throws InputError naming the identity file that is missing or does not fit.
Rig load_ict_facekit(const std::filesystem::path& folder, const std::vector<double>& identity = {});
// True if `folder` looks like an ICT-FaceKit folder (or its FaceXModel/).
bool is_ict_facekit(const std::filesystem::path& folder);

// Writes the rig as a folder (neutral.obj, one OBJ per target, rig.json). The folder is
// assembled under a temporary name and renamed into place, so a failure leaves nothing.
// Throws InputError if `folder` exists and is not empty.
void save_rig(const Rig& rig, const std::filesystem::path& folder);

// Parses inclusive ranges [[a,b],...] or a flat index list into sorted unique indices,
// each below `num_vertices`; `field` names the JSON field in errors.
std::vector<int> parse_vertex_set(const std::string& json_text, int num_vertices,
                                  const std::string& field);

}  // namespace blendmetric
