#include "blendmetric/features/surface_fields.h"

#include <algorithm>
#include <iterator>

#include "blendmetric/geometry/mean_curvature.h"
#include "blendmetric/geometry/normals.h"

namespace blendmetric {

SurfaceAnalyzer::SurfaceAnalyzer(const Triangles& triangles, int num_vertices)
    : triangles_(triangles), topology_(build_topology(triangles, num_vertices)) {}

void SurfaceAnalyzer::tensor(const Positions& positions, const CurvatureOptions& options,
                             CurvatureField& out, CurvatureWorkspace& ws) const {
  if (options.vertices && options.vertices->empty()) {
    const Eigen::Index n = positions.rows();
    out.k_min.setZero(n);
    out.k_max.setZero(n);
    out.ball_area.setZero(n);
    out.dir_min.setZero(n, 3);
    out.dir_max.setZero(n, 3);
  } else {
    normal_cycle_curvature(positions, triangles_, topology_, options, out, ws);
  }
}

const SurfaceFields& SurfaceAnalyzer::compute(const Positions& positions,
                                              const SurfaceFieldOptions& options) {
  vertex_normals(positions, triangles_, topology_, fields_.normals);
  const bool cotan = options.compute_saliency && options.cotan_saliency_curvature;
  if (cotan) {
    cotan_mean_curvature(positions, triangles_, topology_, fields_.normals,
                         fields_.saliency_curvature, &boundary_);
  }
  CurvatureOptions curvature = options.curvature;
  curvature.normals = &fields_.normals;  // the same vertex_normals(), computed once
  static const std::vector<int> kNone;
  if (!options.compute_curvature) curvature.vertices = &kNone;
  const TaskRunner* runner = options.curvature.runner;
  if (cotan && curvature.vertices && !curvature.vertices->empty() && runner &&
      runner->threads() > 1) {
    // Saliency needs the tensor on the boundary only: one task computes that and then
    // saliency (whose own tasks the runner spreads), the other the tensor at the other
    // requested vertices meanwhile (in chunks the runner spreads), so the threads stay
    // busy.
    tensor_vertices_.clear();
    std::set_difference(curvature.vertices->begin(), curvature.vertices->end(), boundary_.begin(),
                        boundary_.end(), std::back_inserter(tensor_vertices_));
    CurvatureOptions at_boundary = curvature, elsewhere = curvature;
    at_boundary.vertices = &boundary_;
    at_boundary.runner = nullptr;
    elsewhere.vertices = &tensor_vertices_;
    runner->run(2, [&](int task) {
      if (task == 0) {
        tensor(positions, at_boundary, fields_.curvature, curvature_workspace_);
        for (int b : boundary_) {
          fields_.saliency_curvature[b] =
              0.5 * (fields_.curvature.k_min[b] + fields_.curvature.k_max[b]);
        }
        mesh_saliency(positions, topology_, fields_.saliency_curvature, options.saliency,
                      fields_.saliency, &saliency_workspace_);
      } else {
        tensor(positions, elsewhere, elsewhere_curvature_, elsewhere_workspace_);
      }
    });
    CurvatureField& c = fields_.curvature;
    c.radius = std::max(c.radius, elsewhere_curvature_.radius);  // 0 where a list was empty
    for (int v : tensor_vertices_) {
      c.k_min[v] = elsewhere_curvature_.k_min[v];
      c.k_max[v] = elsewhere_curvature_.k_max[v];
      c.ball_area[v] = elsewhere_curvature_.ball_area[v];
      c.dir_min.row(v) = elsewhere_curvature_.dir_min.row(v);
      c.dir_max.row(v) = elsewhere_curvature_.dir_max.row(v);
    }
    fields_.k_mean = 0.5 * (c.k_min + c.k_max);
    fields_.k_gauss = c.k_min.cwiseProduct(c.k_max);
    return fields_;
  }
  if (curvature.vertices && options.compute_saliency) {
    // Saliency needs the tensor's mean curvature wherever the cotangent one is missing.
    tensor_vertices_.clear();
    if (cotan) {
      std::set_union(curvature.vertices->begin(), curvature.vertices->end(), boundary_.begin(),
                     boundary_.end(), std::back_inserter(tensor_vertices_));
      curvature.vertices = &tensor_vertices_;
    } else {
      curvature.vertices = nullptr;
    }
  }
  tensor(positions, curvature, fields_.curvature, curvature_workspace_);
  fields_.k_mean = 0.5 * (fields_.curvature.k_min + fields_.curvature.k_max);
  fields_.k_gauss = fields_.curvature.k_min.cwiseProduct(fields_.curvature.k_max);
  if (options.compute_saliency) {
    if (cotan) {
      for (int b : boundary_) fields_.saliency_curvature[b] = fields_.k_mean[b];
    } else {
      fields_.saliency_curvature = fields_.k_mean;
    }
    mesh_saliency(positions, topology_, fields_.saliency_curvature, options.saliency,
                  fields_.saliency, &saliency_workspace_);
  }
  return fields_;
}

}  // namespace blendmetric
