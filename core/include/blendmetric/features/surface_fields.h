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
  CurvatureOptions curvature;
  SaliencyOptions saliency;
  bool compute_saliency = true;
};

struct SurfaceFields {
  Positions normals;       // unit, outward for counter-clockwise triangles
  CurvatureField curvature;
  Eigen::VectorXd k_mean;  // (k_min + k_max) / 2
  Eigen::VectorXd k_gauss; // k_min * k_max
  Eigen::VectorXd saliency;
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

 private:
  Triangles triangles_;
  MeshTopology topology_;
  SurfaceFields fields_;
  CurvatureWorkspace curvature_workspace_;
  SaliencyWorkspace saliency_workspace_;
};

}  // namespace blendmetric
