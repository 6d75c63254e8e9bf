// The GLSL files of shaders/, compiled into the binaries so an installed program needs no
// data path (path = file name, e.g. "mesh.frag").
#pragma once

#include <vector>

#include "blendmetric/io/embedded_assets.h"

namespace blendmetric::render {

const std::vector<EmbeddedAsset>& embedded_shaders();

}  // namespace blendmetric::render
