#include "blendmetric/features/surface_fields.h"

#include <algorithm>
#include <iterator>

#include "blendmetric/geometry/mean_curvature.h"
#include "blendmetric/geometry/normals.h"

namespace blendmetric {

SurfaceAnalyzer::SurfaceAnalyzer(const Triangles& triangles, int num_vertices)
    : triangles_(triangles), topology_(build_topology(triangles, num_vertices)) {}

const SurfaceFields& SurfaceAnalyzer::compute(const Positions& positions,
                                              const SurfaceFieldOptions& options) {
  vertex_normals(positions, triangles_, topology_, fields_.normals);
  const bool cotan = options.compute_saliency && options.cotan_saliency_curvature;
  if (cotan) {
    cotan_mean_curvature(positions, triangles_, topology_, fields_.normals, fields_.saliency_curvature, &boundary_);
  }
  CurvatureOptions curvature = options.curvature;
  curvature.normals = &fields_.normals;  // the same vertex_normals(), computed once
  static const std::vector<int> kNone;
  if (!options.compute_curvature) curvature.vertices = &kNone;
  if (curvature.vertices && options.compute_saliency) {
    // Saliency needs the tensor's mean curvature wherever the cotangent one is missing.
    tensor_vertices_.clear();
    if (cotan) {
      std::set_union(curvature.vertices->begin(), curvature.vertices->end(), boundary_.begin(), boundary_.end(),
                     std::back_inserter(tensor_vertices_));
      curvature.vertices = &tensor_vertices_;
    } else {
      curvature.vertices = nullptr;
    }
  }
  if (curvature.vertices && curvature.vertices->empty()) {
    const Eigen::Index n = positions.rows();
    fields_.curvature.k_min.setZero(n);
    fields_.curvature.k_max.setZero(n);
    fields_.curvature.ball_area.setZero(n);
    fields_.curvature.dir_min.setZero(n, 3);
    fields_.curvature.dir_max.setZero(n, 3);
  } else {
    normal_cycle_curvature(positions, triangles_, topology_, curvature, fields_.curvature, curvature_workspace_);
  }
  fields_.k_mean = 0.5 * (fields_.curvature.k_min + fields_.curvature.k_max);
  fields_.k_gauss = fields_.curvature.k_min.cwiseProduct(fields_.curvature.k_max);
  if (options.compute_saliency) {
    if (cotan) {
      for (int b : boundary_) fields_.saliency_curvature[b] = fields_.k_mean[b];
    } else {
      fields_.saliency_curvature = fields_.k_mean;
    }
    mesh_saliency(positions, topology_, fields_.saliency_curvature, options.saliency, fields_.saliency,
                  &saliency_workspace_);
  }
  return fields_;
}

}  // namespace blendmetric
