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
  // Per vertex, the surface vertex it is for geometry: the lowest index that coincides
  // with it in the neutral and in every target (seam duplicates of glTF and OBJ files);
  // empty when no vertex coincides with another. Curvature, saliency, normals and
  // landmarks see each surface vertex once; rendering and export keep every vertex.
  std::vector<int> surface_vertex;
  // What loading decided that a user should know (seams welded, names mapped, targets
  // a preset used, meshes joined); `info` prints them.
  std::vector<std::string> notes;
  // For a rig read from glTF: the file and the meshes it was made of (main mesh first),
  // so results can be written back into that file (gltf_export.h).
  std::string gltf_file;
  std::vector<int> gltf_meshes;

  int num_vertices() const { return neutral.num_vertices(); }
  int num_targets() const { return static_cast<int>(target_names.size()); }
  // Index of a target by name, or -1.
  int target_index(const std::string& name) const;
};

// Finds the rig's seam duplicates (vertex_welding.h) within 1e-6 of the neutral's
// bounding-box diagonal and stores them in surface_vertex (cleared when there are none),
// with a note naming how many vertices were welded. Returns that count.
int weld_seams(Rig& rig);
// The surface vertex of v (v itself when the rig has no seams).
inline int surface_vertex_of(const Rig& rig, int v) {
  return rig.surface_vertex.empty() ? v : rig.surface_vertex[static_cast<size_t>(v)];
}

// The surface the features see: the triangles with every corner in the feature region,
// corners replaced by their surface vertices (so the surface is one piece across seams;
// triangles outside the region do not join it). Indices are full-mesh.
Triangles surface_triangles(const Rig& rig);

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
// Euclidean projection onto {lower <= w <= upper, sum w <= budget}: clamp(w - tau, lower,
// upper) with the smallest tau >= 0 that meets the budget. Needs sum lower <= budget
// (else the set is empty and the lower limits are returned).
Eigen::VectorXd project_bounded_simplex(const Eigen::VectorXd& weights,
                                        const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                        double budget);

}  // namespace blendmetric
