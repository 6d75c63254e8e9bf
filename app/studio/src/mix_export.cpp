#include "blendmetric/studio/mix_export.h"

#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/gltf_export.h"

namespace blendmetric::studio {

void export_mix(const Rig& rig, const Eigen::VectorXd& weights, const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".obj") {
    write_obj(path, rig.neutral, blend(rig, weights));
  } else if (ext == ".gltf" || ext == ".glb") {
    write_gltf_pose(rig, weights, path);
  } else {
    throw InputError("export: " + path.string() + " is neither .obj, .gltf nor .glb");
  }
}

}  // namespace blendmetric::studio
