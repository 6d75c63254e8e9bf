#include "blendmetric/features/surface_fields.h"

#include "blendmetric/geometry/normals.h"

namespace blendmetric {

SurfaceAnalyzer::SurfaceAnalyzer(const Triangles& triangles, int num_vertices)
    : triangles_(triangles), topology_(build_topology(triangles, num_vertices)) {}

const SurfaceFields& SurfaceAnalyzer::compute(const Positions& positions,
                                              const SurfaceFieldOptions& options) {
  vertex_normals(positions, triangles_, topology_, fields_.normals);
  normal_cycle_curvature(positions, triangles_, topology_, options.curvature, fields_.curvature,
                         curvature_workspace_);
  fields_.k_mean = 0.5 * (fields_.curvature.k_min + fields_.curvature.k_max);
  fields_.k_gauss = fields_.curvature.k_min.cwiseProduct(fields_.curvature.k_max);
  if (options.compute_saliency) {
    mesh_saliency(positions, topology_, fields_.k_mean, options.saliency, fields_.saliency,
                  &saliency_workspace_);
  }
  return fields_;
}

}  // namespace blendmetric
