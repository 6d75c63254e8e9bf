// Short identities for a rig and for its mesh, stored with a learned metric so a metric
// can be matched to the rig (and the mesh) its features came from.
#pragma once

#include <string>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

// FNV-1a 64 over, in order and as little-endian 64-bit integers: the vertex count, the
// target count, each target name's length and bytes, and every neutral coordinate
// quantised to round(x * 1e6) (so re-saving an OBJ with 6+ decimals keeps the
// fingerprint; non-finite coordinates hash as a fixed sentinel). Returns 16 lowercase
// hex digits. Target shapes, the constraint, the feature region and landmarks are not
// included: they change the features but not which face the rig is.
std::string rig_fingerprint(const Rig& rig);

// The mesh a rig's features are computed on, whatever its shape: FNV-1a 64 over the
// vertex count, the triangle count and every triangle's vertex indices, the feature
// region's size and vertices (feature_vertices). Another person of ICT-FaceKit
// (--identity), a derived target set or moved vertices keep it; another mesh, a
// re-triangulation or another feature region changes it. 16 lowercase hex digits.
std::string mesh_fingerprint(const Rig& rig);

}  // namespace blendmetric
