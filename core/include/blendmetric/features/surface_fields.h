// Per-vertex surface fields of one mesh shape — unit normals, normal-cycle principal
// curvatures (Eq. 2) and mesh saliency (Eq. 3) — computed for positions that change
// while the connectivity stays fixed (the expressions of a rig). Buffers are reused
// between calls, so evaluating many expressions does not allocate.
#pragma once

#include "blendmetric/geometry/curvature.h"
#include "blendmetric/geometry/saliency.h"
#include "blendmetric/geometry/topology.h"

namespace blendmetric {

struct SurfaceFieldOptions {
  // Eq. 2 options; with `curvature.vertices` set the tensor is evaluated only there
  // (and at boundary vertices, which saliency needs), the rest of k_min/k_max is 0.
  CurvatureOptions curvature;
  // The mean curvature that saliency smooths: the cotangent-Laplacian estimate at
  // interior vertices (as Lee et al. used a local estimator) with the Eq. 2 tensor on
  // the boundary; false uses the Eq. 2 tensor everywhere (slower, needs it at every
  // vertex).
  SaliencyOptions saliency;
  bool cotan_saliency_curvature = true;
  bool compute_saliency = true;
  // false: no Eq. 2 tensor except where saliency needs it (k_* are 0 elsewhere), for
  // callers that do not use the curvature fields (a metric without k_* weights).
  bool compute_curvature = true;
  // With curvature.runner set (more than one thread), the tensor away from the boundary
  // is computed while saliency runs (saliency.runner, if set, splits saliency further).
};

struct SurfaceFields {
  Positions normals;  // unit, outward for counter-clockwise triangles
  CurvatureField curvature;
  Eigen::VectorXd k_mean;   // (k_min + k_max) / 2
  Eigen::VectorXd k_gauss;  // k_min * k_max
  Eigen::VectorXd saliency;
  Eigen::VectorXd saliency_curvature;  // the mean curvature saliency smoothed
};

class SurfaceAnalyzer {
 public:
  // `triangles` index [0, num_vertices); the analyzer keeps its own copy.
  SurfaceAnalyzer(const Triangles& triangles, int num_vertices);
  // Computes every field for `positions` (num_vertices x 3) into fields().
  const SurfaceFields& compute(const Positions& positions, const SurfaceFieldOptions& options);
  const SurfaceFields& fields() const { return fields_; }
  const MeshTopology& topology() const { return topology_; }
  const Triangles& triangles() const { return triangles_; }
  // The last saliency's workspace (which sigmas were exact: num_exact).
  const SaliencyWorkspace& saliency_workspace() const { return saliency_workspace_; }

 private:
  Triangles triangles_;
  MeshTopology topology_;
  SurfaceFields fields_;
  CurvatureWorkspace curvature_workspace_;
  SaliencyWorkspace saliency_workspace_;
  // Eq. 2 tensor with the empty-list case short-cut.
  void tensor(const Positions& positions, const CurvatureOptions& options, CurvatureField& out,
              CurvatureWorkspace& ws) const;

  std::vector<int> boundary_, tensor_vertices_;
  // With a runner: the tensor away from the boundary, computed beside saliency.
  CurvatureField elsewhere_curvature_;
  CurvatureWorkspace elsewhere_workspace_;
};

}  // namespace blendmetric
