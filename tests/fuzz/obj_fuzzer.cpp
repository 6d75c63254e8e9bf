// OBJ meshes (vertices, faces, polygons, texture and normal indices).
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/input_error.h"
#include "fuzz_target.h"

BLENDMETRIC_FUZZ_TARGET(try {
  blendmetric::parse_obj(text, "fuzz.obj");
} catch (const blendmetric::InputError&){})
