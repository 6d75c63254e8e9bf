// The standard geometric blendshape solve, the way existing tools fit (Audio2Face's
// blendshape solve, for one): bounded least squares on vertex positions,
//
//   min_w  || B w - (x_ref - b_0) ||^2   over the rig's constraint set (box or simplex),
//
// B the target deltas (Eq. 1) restricted to the feature region (the vertices the
// Euclidean baseline of paper 4.2 measures; eyeballs and teeth do not pull the fit).
// Solved on the n x n normal equations G = B^T B, c = B^T d by accelerated projected
// gradient (FISTA with adaptive restart; the projection is project_weights), stopping
// when the projected-gradient step is below `tolerance`.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "blendmetric/rig/rig.h"
#include "blendmetric/rig/weight_limits.h"

namespace blendmetric {

struct GeometricFitOptions {
  int max_iterations = 200000;
  // Stop when |w - P(w - grad / L)| <= tolerance * max(1, |w|) (weight units).
  double tolerance = 1e-12;
  bool feature_region_only = true;  // false: every vertex of the mesh counts
  // Per-target limits and locks within the rig's constraint (weight_limits.h); none: the
  // constraint alone. Must be valid for the rig (WeightLimits::invalid).
  std::optional<WeightLimits> limits;
};

struct GeometricFitSummary {
  Eigen::VectorXd weights;  // satisfies the constraint exactly (a projection's output)
  double vertex_rms = 0;    // sqrt(mean |f(w) - x_ref|^2) over the fitted vertices (mesh units)
  int nonzero = 0;          // weights > 0
  int iterations = 0;
  double seconds = 0;
  bool converged = false;
};

// Inputs: `reference` N x 3 positions in the rig's vertex order (mesh units).
// Throws InputError if the vertex count differs.
GeometricFitSummary fit_geometric(const Rig& rig, const Positions& reference,
                                  const GeometricFitOptions& options = {});

// The solver core: min 1/2 w^T G w - c^T w over `constraint`, G symmetric positive
// semi-definite (n x n). `iterations` and `converged` (optional) report the run.
Eigen::VectorXd constrained_least_squares(const Eigen::MatrixXd& G, const Eigen::VectorXd& c,
                                          WeightConstraint constraint,
                                          const GeometricFitOptions& options = {},
                                          int* iterations = nullptr, bool* converged = nullptr);

// Root mean square of the per-vertex distance between the blend of `weights` and
// `reference` over `vertices` (all when empty), in mesh units.
double vertex_rms_error(const Rig& rig, const Eigen::VectorXd& weights, const Positions& reference,
                        const std::vector<int>& vertices = {});

}  // namespace blendmetric
