#include "blendmetric/features/landmarks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "blendmetric/io/input_error.h"

namespace blendmetric {

Eigen::VectorXd displacement_variance(const Rig& rig, const UnitBoxTransform& transform) {
  const int nv = rig.num_vertices();
  const int n = rig.num_targets();
  Eigen::VectorXd var = Eigen::VectorXd::Zero(nv);
  if (n == 0) return var;
  // Positions are neutral + delta_k (delta_0 = 0), so the variance of positions equals
  // the variance of the deltas: mean of |d|^2 minus |mean d|^2, over n+1 samples.
  const double inv = 1.0 / (n + 1);
  for (int i = 0; i < nv; ++i) {
    double sq = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d d = rig.deltas.block<3, 1>(3 * i, k);
      sum += d;
      sq += d.squaredNorm();
    }
    var[i] = std::max(0.0, sq * inv - (sum * inv).squaredNorm());
  }
  return var * (transform.scale * transform.scale);
}

std::vector<int> select_landmarks(const Rig& rig, const UnitBoxTransform& transform,
                                  const std::vector<int>& candidates,
                                  const LandmarkOptions& options) {
  if (!rig.landmarks.empty()) return rig.landmarks;
  const Eigen::VectorXd var = displacement_variance(rig, transform);
  std::vector<int> pool = candidates;
  if (pool.empty()) {
    pool.resize(static_cast<size_t>(rig.num_vertices()));
    std::iota(pool.begin(), pool.end(), 0);
  }
  // A seam duplicate is its surface vertex again: only the surface vertex can be picked.
  std::erase_if(pool, [&](int i) { return !(var[i] > 0) || surface_vertex_of(rig, i) != i; });
  std::vector<int> out;
  if (options.count <= 0 && options.threshold > 0) {
    double largest = 0;
    for (int i : pool) {
      if (var[i] > options.threshold) out.push_back(i);
      largest = std::max(largest, var[i]);
    }
    // No landmark would make every feature 0.
    if (out.empty()) {
      char what[160];
      std::snprintf(
          what, sizeof what,
          "--landmark-threshold: %g selects no vertex (the largest displacement variance is %g)",
          options.threshold, largest);
      throw InputError(what);
    }
    return out;
  }

  // The share is of surface vertices: seam duplicates do not add landmarks.
  size_t surface = 0;
  if (candidates.empty()) {
    for (int v = 0; v < rig.num_vertices(); ++v) surface += surface_vertex_of(rig, v) == v;
  } else {
    for (int v : candidates) surface += surface_vertex_of(rig, v) == v;
  }
  size_t keep =
      options.count > 0
          ? static_cast<size_t>(options.count)
          : static_cast<size_t>(std::lround(options.share * static_cast<double>(surface)));
  keep = std::min(keep, pool.size());
  // Ties broken by vertex index so the selection is deterministic.
  std::partial_sort(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(keep), pool.end(),
                    [&](int a, int b) { return var[a] != var[b] ? var[a] > var[b] : a < b; });
  out.assign(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(keep));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace blendmetric
