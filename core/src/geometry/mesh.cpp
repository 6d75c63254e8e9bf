#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

void triangulate_polygons(Mesh& mesh) {
  int count = 0;
  for (int f = 0; f < mesh.num_polygons(); ++f) {
    count += mesh.polygon_offsets[f + 1] - mesh.polygon_offsets[f] - 2;
  }
  mesh.triangles.resize(count, 3);
  const bool materials = mesh.polygon_material.size() == static_cast<size_t>(mesh.num_polygons());
  mesh.triangle_material.clear();
  int t = 0;
  for (int f = 0; f < mesh.num_polygons(); ++f) {
    const int begin = mesh.polygon_offsets[f];
    const int end = mesh.polygon_offsets[f + 1];
    for (int i = begin + 1; i + 1 < end; ++i) {
      mesh.triangles.row(t++) << mesh.polygon_indices[begin], mesh.polygon_indices[i],
          mesh.polygon_indices[i + 1];
      if (materials)
        mesh.triangle_material.push_back(mesh.polygon_material[static_cast<size_t>(f)]);
    }
  }
}

}  // namespace blendmetric
