// Landmark selection (paper section 3.5): vertices whose variance of displacement
// through the morph targets is high.
//
// Variance of displacement of vertex i: the n+1 shapes (neutral and n targets at weight
// 1) are samples of the vertex's position p_k(i); its variance is the trace of their
// covariance, var_i = 1/(n+1) * sum_k |p_k(i) - mean_k p_k(i)|^2, in the rig's unit-box
// units. A vertex no target moves has variance 0.
#pragma once

#include <vector>

#include "blendmetric/features/preprocessing.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct LandmarkOptions {
  // Exactly one rule applies, in this order: count > 0 keeps the `count` most varying
  // vertices; threshold > 0 keeps vertices with variance above it; otherwise the top
  // `share` of candidate vertices (default 18%, the paper's 382 of 2,126).
  int count = 0;
  double threshold = 0.0;
  double share = 382.0 / 2126.0;
};

// Per-vertex displacement variance as defined above (scaled by `transform.scale^2`).
Eigen::VectorXd displacement_variance(const Rig& rig, const UnitBoxTransform& transform);

// Landmark vertex indices, sorted, chosen among `candidates` (all vertices if empty).
// Vertices with zero variance are never selected. The rig's explicit `landmarks`, when
// present, are returned as they are.
std::vector<int> select_landmarks(const Rig& rig, const UnitBoxTransform& transform,
                                  const std::vector<int>& candidates,
                                  const LandmarkOptions& options);

}  // namespace blendmetric
