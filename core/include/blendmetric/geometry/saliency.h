// Mesh saliency after Lee, Varshney and Jacobs, "Mesh Saliency", SIGGRAPH 2005.
//
// For a scale sigma the Gaussian-weighted average of the mean curvature C is (Eq. 3)
//
//   G(C, sigma)(v) = sum_x C(x) w(|x - v|) / sum_x w(|x - v|),
//   w(d) = exp(-d^2 / (2 sigma^2)) - exp(-2),
//
// over the mesh vertices x with Euclidean |x - v| < 2 sigma (v itself included, weight
// 1 - e^-2). Lee et al. truncate the Gaussian at 2 sigma, where it is still e^-2 = 0.135:
// a vertex crossing the edge of a ball then changes its average by a jump. The kernel
// here is the same Gaussian lowered by its value at the edge, so it falls to 0 there and
// G is continuous in the positions (which the fitting assistant's differenced features
// need); the shape inside the ball is unchanged. The centre-surround map of scale i is
// S_i(v) = |G(C, sigma_i)(v) - G(C, 2 sigma_i)(v)| with sigma_i = scales[i] * epsilon. The
// saliency is sum_i N(S_i), where N is Lee's (after Itti) non-linear suppression, defined
// exactly at suppress_saliency_map below (continuous as well).
//
// Two paths, chosen per sigma (options.max_exact_neighbours): the exact Gaussian average
// over all pairs of vertices within 2 sigma (O(pairs) time, O(N x sigmas) memory, bit for
// bit on meshes like the 2,500-vertex test meshes), and, for a sigma whose ball holds
// more than max_exact_neighbours vertices on average (estimated from up to 64 sample
// vertices, independent of the vertex order), a cell approximation: the averages of cells
// of side sigma / 2.5, expanded to first order about each cell's centroid, with each
// vertex's G clamped to the range of C. Its time
// per vertex stays bounded (the cells of a surface number ~ area / h^2 whatever N). A
// constant curvature stays exactly constant (zero maps) and a neighbourhood without
// finite curvature gives G = 0 on both paths. The construction of both paths and the
// measured error of the cells against the exact path: docs/derivations.md, "Mesh
// saliency"; per-call times: tests/benchmarks/saliency_benchmark.cpp.
//
// The default epsilon follows the axis-aligned bounding box (as in the paper), so a rotation
// can change it slightly; pass options.epsilon for exact rotation invariance.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "blendmetric/geometry/mesh.h"
#include "blendmetric/geometry/spatial_grid.h"
#include "blendmetric/geometry/task_runner.h"
#include "blendmetric/geometry/topology.h"

namespace blendmetric {

struct SaliencyOptions {
  double epsilon = 0.0;                          // length; <= 0: saliency_epsilon(V)
  std::vector<double> scales = {2, 3, 4, 5, 6};  // sigma_i / epsilon, each finite and > 0
  bool nonlinear_suppression = true;
  // Persistence at which a local maximum counts fully in the suppression's mean of other
  // maxima (suppress_saliency_map), in units of the [0, 1]-normalised map. 0 counts every
  // maximum alike (Lee's rule, which jumps where a maximum appears or vanishes).
  double suppression_prominence = 1e-2;
  // The switch (see above): a sigma whose ball holds more vertices than this on average
  // is averaged by cells. Infinity: every sigma exact; <= 0: every sigma by cells (N > 0).
  // NaN throws.
  double max_exact_neighbours = 256;
  // When set, the exact sums and each sigma by cells may run at once on its threads, and
  // then the suppression of each map (the same results).
  const TaskRunner* runner = nullptr;
};

// Reusable buffers, so that repeated calls on meshes of the same size do not allocate
// (SpatialGrid::build still makes two temporary arrays per call, and the cell
// approximation sizes its array of sources per sigma). After a call the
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
  std::vector<int> half_of;  // per distinct sigma k: m with sigma_m = 2 sigma_k, or -1
  std::vector<int> vertex_cell, cell_count;  // binning
  std::vector<int> cell_order, cell_start;   // cell_order[r] = vertex; cells' first ranks
  Positions P;                               // positions by rank
  // Per rank (C, weight), a non-finite C as (0, 0); per rank and exact sigma (sum w C,
  // sum w), side by side.
  std::vector<double> value_mask, sums;
  Eigen::MatrixXd gaussian;  // distinct sigmas x N by vertex: G(C, sigma)
  std::vector<int> cand_j;   // one cell's query result
  std::vector<double> cand_x, cand_y, cand_z, cand_n, cand_c, cand_fx, cand_fy, cand_fz;
  std::vector<int> nb_at, shell_start;  // one vertex's partners, by shell
  std::vector<std::int64_t> nb_shell;
  std::vector<double> nb_d2, nb_cm, nb_w;  // nb_w: a weight per partner and exact sigma
  std::vector<size_t> nb_offset;
  std::vector<int> component, stack;          // local maxima and the floods' marks
  std::vector<std::pair<double, int>> flood;  // a flood's frontier (a max-heap)
  std::vector<double> maximum_weights, sweep_persistence;
  std::vector<std::pair<double, int>> sweep_order;
  // Maps whose maxima took the global sweep rather than local searches (see
  // suppress_saliency_map), counted over the workspace's life.
  int suppression_sweeps = 0;
  // The switch, for the last call: the first num_exact distinct sigmas were exact, the
  // others by cells; mean_neighbours the estimated mean vertices per ball of each (NaN
  // where not estimated: with N <= max_exact_neighbours every sigma is exact).
  int num_exact = 0;
  std::vector<double> mean_neighbours, neighbour_count;
  // Cell approximation (one sigma at a time): vertices sorted by cell key; the cells'
  // first sorted positions, the tiles' (2 x 2 x 2 cells) first cells; the cells'
  // evaluation points; the sources (cells with a finite curvature): centroid, count, sum of
  // C and first moment sum C (x - centroid) times -2.
  std::vector<std::uint64_t> sort_key, sort_key_tmp;
  std::vector<int> sort_index, sort_index_tmp, box_start, tile_start;
  Positions cell_point, source;
  std::vector<double> source_n, source_c, source_fx, source_fy, source_fz;
  SpatialGrid source_grid;  // over source
  // Per sigma by cells: its G (N), and its own scratch when the sigmas run at once (also
  // the scratch of each map's suppression then).
  std::vector<Eigen::VectorXd> cell_rows;
  std::vector<SaliencyWorkspace> cell_parts;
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
//  2. Vertices are ordered by s, ties by index (lower index above). A local maximum is a
//     vertex with at least one 1-ring neighbour in topo, s > 0 (so a plateau at the
//     minimum never counts) and no neighbour above it; so a plateau of equal values has
//     one, its lowest-index vertex. The global maximum g is the lowest-index vertex with
//     s = M = 1.
//  3. Each other maximum v has a persistence p_v: s_v minus the saddle where its peak
//     joins a higher one (the largest, over paths in topo from v to a vertex above v, of
//     the lowest s on the path), or minus 0 if none can be reached. It counts with weight
//     mu_v = min(1, p_v / prominence), and m = sum mu_v s_v / max(1, sum mu_v).
//     Lee's m is the plain mean of the other maxima (0 without any): the same whenever
//     every maximum stands at least `prominence` above its saddle, but it jumps where a
//     maximum appears or vanishes (at a saddle, p = 0), and the fitting assistant's
//     differenced features with it. Here m, and so the saliency, is continuous in the map
//     (persistence is: |p - p'| <= 2 max|s - s'|). prominence 0: Lee's rule exactly.
//  4. s <- s * (M - m)^2.
// Inputs: topo over map.size() vertices; map finite; prominence finite and >= 0.
// Throws std::invalid_argument on a size mismatch or a bad prominence.
// Cost: one search per maximum over the vertices within `prominence` below it, within a
// budget of 2 N visits; past it, one sweep of the vertices in order (O(N log N)), the
// same result (counted in workspace->suppression_sweeps).
double suppress_saliency_map(const MeshTopology& topo, Eigen::Ref<Eigen::VectorXd> map,
                             SaliencyWorkspace* workspace = nullptr,
                             double prominence = SaliencyOptions{}.suppression_prominence);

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
