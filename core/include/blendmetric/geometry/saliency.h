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
// Exact path. The distinct sigmas (default {2,3,4,5,6,8,10,12} epsilon) are averaged in one
// pass over the pairs of vertices closer than R = 2 x the largest sigma. Vertices are binned
// into cells of side R / 2; one SpatialGrid query per cell (radius R + the cell's radius)
// yields the candidates of all its vertices beyond the cell, its own later members are
// visited directly. Each pair is weighted once, from its lower index, and added to both
// ends, with one weight per distinct sigma whose ball holds it: a vectorisable polynomial
// within a few ulp of std::exp, or, where twice that sigma is exact too, the fourth power
// of that one's weight (exp(-4 a d^2) = exp(-a d^2)^4); (sum w C, sum w) of all sigmas of
// a vertex are stored side by side, so a pair's updates touch one or two cache lines. Cost: O(pairs within
// R) time, O(N x distinct sigmas) memory, no allocation per vertex. With the default epsilon
// (relative to the bounding box) a ball holds a fixed fraction of the vertices, so this alone is
// O(N^2).
//
// Switch. The mean number of vertices per ball (itself included) of each sigma is estimated
// from up to 64 sample vertices (the most central of a cell of side R, cells evenly
// spread; independent of the vertex order). The sigmas whose estimate is at most
// options.max_exact_neighbours (256) are averaged exactly, as above (R then 2 x the largest
// of them); the larger ones by cells. With N <= max_exact_neighbours nothing is estimated:
// every sigma is exact. Meshes like the 2,500-vertex test meshes (largest ball ~70
// vertices) get the exact path, bit for bit; at the default epsilon the cells take over
// from ~10,000 vertices (bump plane: 12 epsilon at 10,000; 6..12 at 40,000; 4..12 at
// 100,000).
//
// Cell approximation of G(C, sigma), per sigma:
//  1. Vertices are sorted into cubic cells of side h = sigma / 2.5 (radix sort on the cell
//     key; h doubles, coarser, only where the box would be over 2^21 cells wide). Each
//     cell with a finite curvature is a source: its count n (the exact weights count
//     vertices), the sum c of C, the centroid m and the first moment f = sum C (x - m).
//  2. G and its gradient are evaluated once per cell, at the centroid e of all its vertices:
//     a source contributes n W to the denominator and c W + f . grad W to the numerator (the
//     first-order Taylor expansion of its vertices' weights about m), W(d) =
//     exp(-|d|^2 / (2 sigma^2)) chi(|d|), d = m - e. The ball's hard edge becomes a ramp
//     of one cell: chi = 1 within 2 sigma - h / 2, 0 beyond 2 sigma + h / 2, linear in
//     |d|^2 between (a cell straddling the edge counts in part; the ramp's derivative is part
//     of the gradient, as the moving edge is part of dG/dv). One grid query per 2 x 2 x 2
//     cells gathers the candidates (~130-180 per cell) for a vectorised loop.
//  3. Each vertex v of the cell gets G(e) + grad G(e) . (v - e), clamped to the range of C.
// Cost per sigma: O(N) for the sort and the sums plus ~150 kernel terms per cell, and the
// cells of a surface number ~ area / h^2 whatever N, so the time per vertex stays bounded
// (per-call times in tests/benchmarks/saliency_benchmark.cpp). A constant curvature stays
// exactly constant (zero maps) and a neighbourhood without finite curvature gives G = 0,
// as on the exact path.
//
// Measured error of the default options against the exact path (max_exact_neighbours =
// infinity); S_i error as rms(S_i - exact S_i) / rms(exact S_i):
//   bump plane, 40,000 vertices, its exact mean curvature: S_i 4-5%, correlation >= 0.9988;
//     saliency correlation 0.9998, max |difference| 1.6% of the maximum, maxima 1.7 epsilon
//     apart (at the same height);
//   the same at 99,856 vertices: S_i 4-8%, correlation >= 0.997; saliency 0.9998, 2.8%;
//   icosphere, 40,962 vertices, a field with features of a few edges: S_i 2-3%, saliency
//     correlation 0.9999, 5%; a smooth field plus noise N(0, 0.3): S_i 5%, 0.9991, 3%.
// For scale: shifting the 40,000 plane's vertices by +-5% (+-20%) of an edge moves the exact
// S_i by 1-8% (2-15%) and its saliency by 1.7% (4.2%). The suppression factors hang on the
// local maxima, i.e. on small differences in flat regions: they agree within 2.5% on the
// bump planes, 4-12% on the icosphere fields, and can differ by up to 20% on a noise-free
// smooth field (where the +-5% shift moves the exact ones by up to 6%).
//
// The default epsilon follows the axis-aligned bounding box (as in the paper), so a rotation
// can change it slightly; pass options.epsilon for exact rotation invariance.
#pragma once

#include <Eigen/Core>
#include <cstdint>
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
  std::vector<int> vertex_cell, cell_count;       // binning
  std::vector<int> cell_order, cell_start;        // cell_order[r] = vertex; cells' first ranks
  Positions P;                                    // positions by rank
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
  std::vector<int> component, stack;  // local-maximum plateaus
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
