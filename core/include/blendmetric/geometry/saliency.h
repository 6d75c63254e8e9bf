// Mesh saliency after Lee, Varshney and Jacobs, "Mesh Saliency", SIGGRAPH 2005.
//
// For a scale sigma the Gaussian-weighted average of the mean curvature C is (Eq. 3)
//
//   G(C, sigma)(v) = sum_x C(x) exp(-|x-v|^2 / (2 sigma^2)) / sum_x exp(-|x-v|^2 / (2 sigma^2)),
//
// over the mesh vertices x with Euclidean |x - v| < 2 sigma (v itself included, weight 1).
// The centre-surround map of scale i is S_i(v) = |G(C, sigma_i)(v) - G(C, 2 sigma_i)(v)| with
// sigma_i = scales[i] * epsilon. The saliency is sum_i N(S_i), where N is Lee's (after Itti)
// non-linear suppression, defined exactly at suppress_saliency_map below.
//
// All the distinct sigmas (default {2,3,4,5,6,8,10,12} epsilon) are averaged in one pass
// over the pairs of vertices closer than R = 2 x the largest sigma. Vertices are binned
// into cells of side R; one SpatialGrid query per cell (radius R + the cell's radius) yields
// the candidates of all its vertices. Each pair is weighted once, from its lower index, and
// added to both ends, with one exp per distinct sigma whose ball holds it (a vectorisable
// polynomial within a few ulp of std::exp). Cost: O(pairs within R) time, O(N x distinct
// sigmas) memory, no allocation per vertex. With the default epsilon (relative to the
// bounding box) the pairs per vertex grow with mesh density, as in the paper; with a fixed
// epsilon the cost is linear in N.
//
// The default epsilon follows the axis-aligned bounding box (as in the paper), so a rotation
// can change it slightly; pass options.epsilon for exact rotation invariance.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "blendmetric/geometry/mesh.h"
#include "blendmetric/geometry/spatial_grid.h"
#include "blendmetric/geometry/topology.h"

namespace blendmetric {

struct SaliencyOptions {
  double epsilon = 0.0;                          // length; <= 0: saliency_epsilon(V)
  std::vector<double> scales = {2, 3, 4, 5, 6};  // sigma_i / epsilon, each finite and > 0
  bool nonlinear_suppression = true;
};

// Reusable buffers, so that repeated calls on meshes of the same size do not allocate
// (SpatialGrid::build still makes two temporary arrays per call). After a call the
// public maps hold its per-scale results, e.g. for visualisation.
struct SaliencyWorkspace {
  // N x scales: S_i(v) = |G(C, sigma_i) - G(C, 2 sigma_i)|, units of C (1 / length).
  Eigen::MatrixXd centre_surround;
  // N x scales (mesh_saliency only): the terms summed into the saliency, i.e. N(S_i), or
  // S_i itself without suppression.
  Eigen::MatrixXd scale_maps;
  // Per scale (mesh_saliency only): the suppression factor (M_i - m_i)^2; 1 without.
  std::vector<double> scale_weights;

  // Internal buffers. "Rank" r is a vertex's position when sorted by cell; the grid and
  // the accumulators work on ranks.
  SpatialGrid grid;                   // over P
  std::vector<double> sigmas, r2, a;  // distinct sigmas / epsilon (ascending); 4 s^2; 1/(2 s^2)
  std::vector<int> centre_index, surround_index;  // per scale: sigma_i, 2 sigma_i in sigmas
  std::vector<int> vertex_cell, cell_count;       // binning
  std::vector<int> cell_order, cell_start;        // cell_order[r] = vertex; cells' first ranks
  Positions P;                                    // positions by rank
  Eigen::VectorXd value, mask;  // curvature by rank; a non-finite one as (0, weight 0)
  Eigen::MatrixXd num, den;     // distinct sigmas x N by rank: sum w C, sum w
  Eigen::MatrixXd gaussian;     // distinct sigmas x N by vertex: G(C, sigma)
  std::vector<int> cand_j;      // one cell's query result
  std::vector<double> cand_x, cand_y, cand_z, cand_d2;
  std::vector<int> nb_at, nb_shell, nb_j, shell_start;  // one vertex's partners, by shell
  std::vector<double> nb_d2, nb_c, nb_m, nb_w;
  std::vector<int> component, stack;  // local-maximum plateaus
};

// epsilon = 0.003 x the length of the diagonal of the axis-aligned bounding box of V (0 for
// fewer than two distinct points).
double saliency_epsilon(const Positions& V);

// Centre-surround maps only (no topology needed).
// Inputs: V (N x 3 positions, finite), mean_curvature (N, 1 / length; a non-finite entry
// is treated as missing: it gets weight 0 in every average), options (suppression ignored).
// Output: maps, N x options.scales.size(), maps(v, i) = S_i(v) >= 0 in the units of C.
// A difference at most 1e-10 x max|C| is round-off of averaging and is stored as 0, so a
// constant curvature gives exactly zero maps. A vertex whose ball holds no finite
// curvature has G = 0. A zero epsilon (all points coincide) gives zero maps.
// Throws std::invalid_argument on a size mismatch, non-finite V, or a scale that is not
// finite and > 0.
void centre_surround_maps(const Positions& V, const Eigen::VectorXd& mean_curvature,
                          const SaliencyOptions& options, Eigen::MatrixXd& maps,
                          SaliencyWorkspace* workspace = nullptr);

// Lee's non-linear suppression of one map, in place; returns the factor (M - m)^2.
//  1. Normalise to the fixed range [0, 1] (Lee, after Itti, normalises each map to a fixed
//     range; here min-max): s <- (s - min s) / (max s - min s). A constant
//     map (max = min, e.g. all zero) becomes all 0 and the factor is 0.
//  2. A local-maximum vertex is one with at least one 1-ring neighbour in topo, s > 0 (so a
//     plateau at the minimum never counts) and s >= s of every 1-ring neighbour. Adjacent
//     local-maximum vertices have equal values; each edge-connected set of them (a
//     plateau) is ONE local maximum with that value.
//  3. M = max s = 1. m = mean value of the local maxima other than the one containing the
//     lowest-index vertex with s = M (another, non-adjacent peak of height M does count).
//     With no other local maximum m = 0, so a single peak keeps factor 1.
//  4. s <- s * (M - m)^2.
// Inputs: topo over map.size() vertices; map finite. Throws std::invalid_argument on a size
// mismatch.
double suppress_saliency_map(const MeshTopology& topo, Eigen::Ref<Eigen::VectorXd> map,
                             SaliencyWorkspace* workspace = nullptr);

// Mesh saliency.
// Inputs: V (N x 3), topo (connectivity of V, for local maxima), mean_curvature (N, 1 /
// length, sign as the caller's convention: only differences matter), options.
// Output: saliency (N), >= 0 and finite: sum_i N(S_i), dimensionless, each term in [0, 1],
// with suppression; sum_i S_i (1 / length) without.
// Throws as centre_surround_maps, and on topo.num_vertices != N.
void mesh_saliency(const Positions& V, const MeshTopology& topo,
                   const Eigen::VectorXd& mean_curvature, const SaliencyOptions& options,
                   Eigen::VectorXd& saliency, SaliencyWorkspace* workspace = nullptr);

}  // namespace blendmetric
