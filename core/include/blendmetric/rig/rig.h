// A blendshape rig: a neutral mesh and named morph targets with the same vertex count
// and order, plus the weight constraint and an optional feature region.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

enum class WeightConstraint {
  kSimplex,  // each w in [0,1] and sum(w) <= 1, as in the paper
  kBox,      // each w in [0,1]
};

const char* to_string(WeightConstraint c);
// Parses "simplex" or "box"; throws InputError naming `field` otherwise.
WeightConstraint parse_constraint(const std::string& text, const std::string& field);

struct Rig {
  std::string name;
  Mesh neutral;
  std::vector<std::string> target_names;
  // Target deltas b_k - b_0 as columns of a 3N x n matrix; row 3i+c is coordinate c of
  // vertex i, so blending is one matrix-vector product.
  Eigen::MatrixXd deltas;
  WeightConstraint constraint = WeightConstraint::kSimplex;
  // Vertices the features are computed on (sorted, unique); empty means all. Lets a
  // full head with eyeballs and teeth render while features see only the face.
  std::vector<int> feature_region;
  // Explicit landmark vertices (sorted, unique); empty means select by variance.
  std::vector<int> landmarks;
  // The rig's own face regions: per vertex an index into region_group_names() or -1;
  // empty when the rig defines none (then they come from the target names; see
  // face_regions.h).
  std::vector<int> regions;

  int num_vertices() const { return neutral.num_vertices(); }
  int num_targets() const { return static_cast<int>(target_names.size()); }
  // Index of a target by name, or -1.
  int target_index(const std::string& name) const;
};

// The feature region's vertices, or every vertex when the rig names no region.
std::vector<int> feature_vertices(const Rig& rig);
// The rows of the target deltas for `vertices` (3 per vertex), as a 3|V| x n matrix, so
// blends restricted to those vertices are one matrix-vector product.
Eigen::MatrixXd deltas_of(const Rig& rig, const std::vector<int>& vertices);

// Appends a target given its full position set (not a delta).
void add_target(Rig& rig, const std::string& name, const Positions& target_positions);

// Eq. 1: f = b_0 + sum_k w_k (b_k - b_0). `weights` has num_targets() entries.
void blend(const Rig& rig, const Eigen::VectorXd& weights, Positions& out);
Positions blend(const Rig& rig, const Eigen::VectorXd& weights);

// Throws InputError naming `field` if the weight vector has the wrong length, is not
// finite, or violates the rig's constraint (tolerance 1e-9).
void check_weights(const Rig& rig, const Eigen::VectorXd& weights, const std::string& field);

// Euclidean projection onto the rig's constraint set (box clamp, or the capped simplex
// {0 <= w <= 1, sum w <= 1}).
Eigen::VectorXd project_weights(const Rig& rig, const Eigen::VectorXd& weights);
// Euclidean projection onto {0 <= w <= 1, sum w <= budget} (budget <= 0 gives zeros).
Eigen::VectorXd project_capped_simplex(const Eigen::VectorXd& weights, double budget);

}  // namespace blendmetric
