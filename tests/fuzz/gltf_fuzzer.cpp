// glTF 2.0 rigs (.gltf JSON with data: buffers, or .glb), through tinygltf and the rig
// reader's accessor, index and transform checks.
#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/gltf_rig.h"
#include "fuzz_target.h"

BLENDMETRIC_FUZZ_TARGET(try {
  blendmetric::parse_gltf_rig(text, "fuzz.glb");
} catch (const blendmetric::InputError&){})
