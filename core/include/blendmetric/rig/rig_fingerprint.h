// A short identity for a rig, stored with a learned metric so a metric can be matched
// to the rig its features came from.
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

}  // namespace blendmetric
