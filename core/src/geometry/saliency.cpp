#include "blendmetric/geometry/saliency.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "vector_clones.h"

namespace blendmetric {
namespace {

// Cell side of the exact path's binning, as a fraction of its radius (speed only).
constexpr double kExactCellPerRadius = 0.5;

// Centre-surround differences at most this fraction of max|C| are averaging round-off.
constexpr double kRoundOff = 1e-10;

// The Gaussian's value at the ball's edge, exp(-2): the kernel is exp(-d^2 / (2 sigma^2))
// minus it, so that it falls to 0 at |d| = 2 sigma and a vertex crossing the edge of a
// ball changes that ball's average continuously (see the header).
constexpr double kEdge = 0.13533528323661269189;  // e^(-2)

// The distinct multipliers {s_i} u {2 s_i}, ascending, and for scale i the indices of
// sigma_i and 2 sigma_i among them.
void distinct_multipliers(const std::vector<double>& scales, std::vector<double>& out,
                          std::vector<int>& centre, std::vector<int>& surround) {
  out.clear();
  for (double s : scales) {
    if (!std::isfinite(s) || !(s > 0) || !std::isfinite(2 * s)) {
      throw std::invalid_argument("mesh saliency: scale " + std::to_string(s) +
                                  " is not finite and > 0");
    }
    out.push_back(s);
    out.push_back(2 * s);
  }
  std::sort(out.begin(), out.end());
  // Merge multipliers equal up to rounding (2 * 3 and 6 are exact, but be safe).
  size_t kept = 0;
  for (size_t k = 0; k < out.size(); ++k) {
    if (kept == 0 || out[k] > out[kept - 1] * (1 + 1e-12)) out[kept++] = out[k];
  }
  out.resize(kept);
  auto index_of = [&](double s) {
    const auto it = std::lower_bound(out.begin(), out.end(), s * (1 - 1e-12));
    return static_cast<int>(it - out.begin());
  };
  centre.clear();
  surround.clear();
  for (double s : scales) {
    centre.push_back(index_of(s));
    surround.push_back(index_of(2 * s));
  }
}

// scale x exp(x) for x <= 0 near [-2, 0], branch-free so that loops over it vectorise
// (std::exp is an opaque call): (scale^(1/8) e^(-1/8) exp(y))^8 with y = x / 8 + 1 / 8,
// exp(y) by its Taylor polynomial of degree kDegree (root8_scale = scale^(1/8)).
template <int kDegree>
inline double scaled_exp(double x, double root8_scale) {
  const double y = x * 0.125 + 0.125;
  double factorial[kDegree + 1] = {1.0};  // exact integers: 1 / d! as the literal would be
  for (int d = 1; d <= kDegree; ++d) factorial[d] = factorial[d - 1] * d;
  double p = 1.0 / factorial[kDegree];
  for (int d = kDegree - 1; d >= 0; --d) p = p * y + 1.0 / factorial[d];
  p *= root8_scale * 0.88249690258459540286;  // e^(-1/8)
  p *= p;
  p *= p;
  return p * p;
}

// exp(x) for x in [-2, 0] (the Gaussian inside its 2-sigma ball), relative error < 3e-15:
// y in [-1/8, 1/8], degree 9 (truncation < 3e-16, amplified 8 times by the squarings).
inline double exp_gaussian(double x) { return scaled_exp<9>(x, 1.0); }

// exp(x) / 2 for x in [-3, 0], relative error < 2e-7 (ample for the cell approximation):
// degree 6.
inline double half_exp(double x) { return scaled_exp<6>(x, 0.91700404320467123174); }  // 2^(-1/8)

// Sorts the vertices into cubic cells of side >= h: cell_order lists them cell by cell,
// cell_start[c] .. cell_start[c + 1] the non-empty cell c (a counting sort).
void bin_vertices(const Positions& V, double h, SaliencyWorkspace& ws) {
  const int n = static_cast<int>(V.rows());
  const Eigen::RowVector3d lo = V.colwise().minCoeff();
  const Eigen::RowVector3d extent = V.colwise().maxCoeff() - lo;
  // At most ~2 cells per vertex (a small epsilon on a large box): bigger cells only give
  // more candidates per query.
  double dims[3];
  while (true) {
    double total = 1;
    for (int c = 0; c < 3; ++c) total *= dims[c] = std::floor(extent[c] / h) + 1;
    if (total <= 2.0 * n + 64) break;
    h *= 1.5;
  }
  const auto nx = static_cast<std::int64_t>(dims[0]), ny = static_cast<std::int64_t>(dims[1]);
  const auto num_cells = static_cast<size_t>(dims[0] * dims[1] * dims[2]);
  ws.vertex_cell.resize(n);
  ws.cell_count.assign(num_cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    std::int64_t idx[3];
    for (int c = 0; c < 3; ++c) {
      idx[c] = std::min(static_cast<std::int64_t>((V(i, c) - lo[c]) / h),
                        static_cast<std::int64_t>(dims[c]) - 1);
    }
    ws.vertex_cell[i] = static_cast<int>((idx[2] * ny + idx[1]) * nx + idx[0]);
    ++ws.cell_count[ws.vertex_cell[i] + 1];
  }
  ws.cell_start.clear();
  for (size_t c = 0; c < num_cells; ++c) {
    if (ws.cell_count[c + 1] > 0) ws.cell_start.push_back(ws.cell_count[c]);
    ws.cell_count[c + 1] += ws.cell_count[c];
  }
  ws.cell_start.push_back(n);
  ws.cell_order.resize(n);
  for (int i = 0; i < n; ++i) ws.cell_order[ws.cell_count[ws.vertex_cell[i]]++] = i;
}

// Adds the terms of the vertex of rank r (all indices below are ranks) to the sums of the
// first K distinct sigmas: its own (weight 1 - kEdge at every sigma) and, for each partner
// j > r closer than 2 x sigma_(K-1) -- the later members of its own cell (ranks r + 1 ..
// end - 1) and the cell's query candidates beyond it (ranks >= end) -- w = exp(-|x_j -
// x_r|^2 / (2 sigma^2)) - kEdge at every sigma whose ball holds j, to both r and j. ws.sums holds,
// per rank, (sum w C, sum w) of each sigma side by side, and ws.value_mask (C, weight) per rank, so
// that a pair's updates touch few cache lines.
BLENDMETRIC_VECTOR_CLONES
void accumulate_vertex(int r, int end, int K, int num_cand, double r2_max, SaliencyWorkspace& ws) {
  const double* vm = ws.value_mask.data();
  const double cr = vm[2 * r], mr = vm[2 * r + 1];
  double* sums = ws.sums.data();
  const size_t stride = 2 * static_cast<size_t>(K);
  double* own = sums + stride * r;
  for (int k = 0; k < K; ++k) {
    own[2 * k] += (1 - kEdge) * cr;
    own[2 * k + 1] += (1 - kEdge) * mr;
  }
  const double* P = ws.P.data();  // row-major: rank i at P[3i .. 3i + 2]
  const double px = P[3 * r], py = P[3 * r + 1], pz = P[3 * r + 2];
  // Partners, compacted without branches (buffers of n entries: no bounds checks).
  int* pj = ws.nb_at.data();
  double* pd2 = ws.nb_w.data();  // scratch until the weights
  int count = 0;
  for (int j = r + 1; j < end; ++j) {
    const double dx = P[3 * j] - px, dy = P[3 * j + 1] - py, dz = P[3 * j + 2] - pz;
    const double d2 = dx * dx + dy * dy + dz * dz;
    pj[count] = j;
    pd2[count] = d2;
    count += d2 < r2_max;
  }
  const double *cx = ws.cand_x.data(), *cy = ws.cand_y.data(), *cz = ws.cand_z.data();
  const int* cj = ws.cand_j.data();
  for (int q = 0; q < num_cand; ++q) {
    const double dx = cx[q] - px, dy = cy[q] - py, dz = cz[q] - pz;
    const double d2 = dx * dx + dy * dy + dz * dz;
    pj[count] = cj[q];
    pd2[count] = d2;
    count += d2 < r2_max;
  }
  // Counting sort by shell (the smallest sigma whose ball holds the partner), so that the
  // partners of sigma k are a prefix.
  // (64-bit shells, as wide as the distances, so that the loop vectorises; with up to
  // 8 sigmas the thresholds are compared in registers, one pass over the partners.)
  std::int64_t* shell = ws.nb_shell.data();
  if (K <= 8) {
    double t[7];
    for (int k = 0; k < 7; ++k)
      t[k] = k + 1 < K ? ws.r2[k] : std::numeric_limits<double>::infinity();
    for (int p = 0; p < count; ++p) {
      const double d2 = pd2[p];
      std::int64_t s = 0;
      for (int k = 0; k < 7; ++k) s += d2 >= t[k];
      shell[p] = s;
    }
  } else {
    std::fill(shell, shell + count, 0);
    for (int k = 0; k + 1 < K; ++k) {
      const double t = ws.r2[k];
      for (int p = 0; p < count; ++p) shell[p] += pd2[p] >= t;
    }
  }
  int* start = ws.shell_start.data();  // K + 1 entries
  std::fill(start, start + K + 1, 0);
  for (int p = 0; p < count; ++p) ++start[shell[p] + 1];
  for (int k = 0; k < K; ++k) start[k + 1] += start[k];
  double *sd2 = ws.nb_d2.data(), *scm = ws.nb_cm.data();
  size_t* soff = ws.nb_offset.data();
  for (int p = 0; p < count; ++p) {
    const int slot = start[shell[p]]++;
    const int j = pj[p];
    sd2[slot] = pd2[p];
    soff[slot] = stride * static_cast<size_t>(j);
    scm[2 * slot] = vm[2 * j];
    scm[2 * slot + 1] = vm[2 * j + 1];
  }
  // start[k] is now the end of shell k: the partners in the ball of sigma k are [0, start[k]).
  // From the largest sigma down, so that a sigma whose double is also exact takes its
  // weights as the fourth power of that one's (exp(-4 a d^2) = exp(-a d^2)^4; within
  // ~16 ulp after two halvings) instead of a polynomial.
  double* weights = ws.nb_w.data();  // K x n entries
  for (int k = K - 1; k >= 0; --k) {
    const int ball = start[k];
    double* w = weights + static_cast<size_t>(k) * count;
    if (const int m = ws.half_of[k]; m >= 0 && m < K) {
      const double* wm = weights + static_cast<size_t>(m) * count;
      for (int p = 0; p < ball; ++p) {
        const double w2 = wm[p] * wm[p];
        w[p] = w2 * w2;
      }
    } else {
      const double ak = ws.a[k];
      for (int p = 0; p < ball; ++p) w[p] = exp_gaussian(-sd2[p] * ak);  // in (-2, 0]
    }
    double sum_wc = 0, sum_w = 0;
    double* at_k = sums + 2 * k;
    for (int p = 0; p < ball; ++p) {
      const double wp = w[p] - kEdge;  // w[p] stays the Gaussian, for the next sigma down
      sum_wc += wp * scm[2 * p];
      sum_w += wp * scm[2 * p + 1];
      double* to = at_k + soff[p];
      to[0] += wp * cr;
      to[1] += wp * mr;
    }
    own[2 * k] += sum_wc;
    own[2 * k + 1] += sum_w;
  }
}

// The centre of the bounding box of a block of points (rows), and the largest distance of
// a point from it.
template <class Block>
double bounding_ball(const Block& points, Eigen::RowVector3d& centre) {
  centre = 0.5 * (points.colwise().minCoeff() + points.colwise().maxCoeff());
  return std::sqrt((points.rowwise() - centre).rowwise().squaredNorm().maxCoeff());
}

// Sorts the vertices by cell (of side >= cell_size, see bin_vertices), fills P and
// value_mask by rank and builds the grid over P with that cell size.
void bin_by_rank(const Positions& V, const Eigen::VectorXd& C, double cell_size,
                 SaliencyWorkspace& ws) {
  const Eigen::Index n = V.rows();
  bin_vertices(V, cell_size, ws);
  ws.P.resize(n, 3);
  ws.value_mask.resize(2 * static_cast<size_t>(n));
  for (Eigen::Index r = 0; r < n; ++r) {
    const int v = ws.cell_order[r];
    ws.P.row(r) = V.row(v);
    // A non-finite curvature is missing: value 0 with weight 0.
    const bool ok = std::isfinite(C[v]);
    ws.value_mask[2 * r] = ok ? C[v] : 0.0;
    ws.value_mask[2 * r + 1] = ok ? 1.0 : 0.0;
  }
  ws.grid.build(ws.P, cell_size);
}

// The exact sums (by rank, in ws.sums) of the first K distinct sigmas, over the pairs
// closer than radius = 2 sigma_(K-1); the vertices binned by bin_by_rank (any cell size: a
// cell's query covers radius + the cell's radius).
void exact_sums(int K, double radius, SaliencyWorkspace& ws) {
  const int n = static_cast<int>(ws.P.rows());
  const double r2_max = ws.r2[K - 1];
  // Each pair is weighted once, from its lower rank, and added to both ends (w is
  // symmetric).
  ws.sums.assign(2 * static_cast<size_t>(K) * n, 0.0);
  // A vertex has at most n partners and a query yields at most n points: with buffers of
  // n the loops need no bounds checks, and can store unconditionally and advance by a
  // test (no branch).
  for (auto* b : {&ws.cand_x, &ws.cand_y, &ws.cand_z, &ws.nb_d2}) b->resize(n);
  ws.nb_w.resize(static_cast<size_t>(K) * n);  // a weight per partner and sigma
  for (auto* b : {&ws.cand_j, &ws.nb_at}) b->resize(n);
  ws.nb_shell.resize(n);
  ws.nb_cm.resize(2 * static_cast<size_t>(n));
  ws.nb_offset.resize(n);
  int* cand_j = ws.cand_j.data();
  double *cand_x = ws.cand_x.data(), *cand_y = ws.cand_y.data(), *cand_z = ws.cand_z.data();
  const double* P = ws.P.data();  // row-major, by rank
  const int num_cells = static_cast<int>(ws.cell_start.size()) - 1;
  for (int cell = 0; cell < num_cells; ++cell) {
    // One query serves every vertex of the cell: a partner within `radius` of a member
    // lies within radius + rho of the members' box centre c (triangle inequality). Only
    // ranks beyond the cell are kept: pairs with lower ranks were done from their lower
    // end, and the cell's own members are visited directly.
    const int begin = ws.cell_start[cell], end = ws.cell_start[cell + 1];
    Eigen::RowVector3d c;
    const double rho = bounding_ball(ws.P.middleRows(begin, end - begin), c);
    // The indices first, then the positions of the kept ones (a query scans ~4 points
    // per one it keeps); the factor covers the rounding of the distance test.
    const int num_cand = ws.grid.compact_within(
        c, (radius + rho) * (1 + 1e-12), [end](int j) { return j >= end; }, cand_j);
    for (int q = 0; q < num_cand; ++q) {
      const double* p = P + 3 * static_cast<size_t>(cand_j[q]);
      cand_x[q] = p[0];
      cand_y[q] = p[1];
      cand_z[q] = p[2];
    }
    for (int r = begin; r < end; ++r) accumulate_vertex(r, end, K, num_cand, r2_max, ws);
  }
}

// Estimates, for every distinct sigma k, the mean over the vertices of the number of
// vertices (itself included) closer than 2 sigma_k: the count around one vertex of each of
// up to kNeighbourSamples cells of the binning (evenly spread over its non-empty cells, so
// all of them when there are fewer), weighted by the cell's vertex count. The vertex is
// chosen by position (below), so the estimate does not depend on the order of the
// vertices. The binning and grid are bin_by_rank's at cells >= radius, the largest 2 sigma.
constexpr int kNeighbourSamples = 64;

void estimate_mean_neighbours(double radius, SaliencyWorkspace& ws) {
  const int K = static_cast<int>(ws.r2.size());
  const int num_cells = static_cast<int>(ws.cell_start.size()) - 1;
  const int samples = std::min(num_cells, kNeighbourSamples);
  ws.mean_neighbours.assign(K, 0.0);
  ws.neighbour_count.resize(K);
  double total = 0;
  for (int s = 0; s < samples; ++s) {
    const int cell = static_cast<int>(static_cast<std::int64_t>(s) * num_cells / samples);
    const int begin = ws.cell_start[cell], end = ws.cell_start[cell + 1];
    // The vertex closest to the centre of the cell's box, the lexicographically smallest
    // position among equals.
    Eigen::RowVector3d centre;
    bounding_ball(ws.P.middleRows(begin, end - begin), centre);
    int rep = begin;
    double best = (ws.P.row(begin) - centre).squaredNorm();
    for (int r = begin + 1; r < end; ++r) {
      const double d2 = (ws.P.row(r) - centre).squaredNorm();
      const auto p = ws.P.row(r), q = ws.P.row(rep);
      if (d2 < best || (d2 == best && std::lexicographical_compare(p.data(), p.data() + 3, q.data(),
                                                                   q.data() + 3))) {
        best = d2;
        rep = r;
      }
    }
    std::fill(ws.neighbour_count.begin(), ws.neighbour_count.end(), 0.0);
    ws.grid.for_each_within(ws.P.row(rep), radius, [&](int, double d2) {
      for (int k = 0; k < K; ++k) ws.neighbour_count[k] += d2 < ws.r2[k];
    });
    const double weight = end - begin;
    total += weight;
    for (int k = 0; k < K; ++k) ws.mean_neighbours[k] += weight * ws.neighbour_count[k];
  }
  for (double& m : ws.mean_neighbours) m /= total;
}

// LSD radix sort of (key, index) pairs on the low `bits` bits of the keys (stable).
void radix_sort(int bits, SaliencyWorkspace& ws) {
  constexpr int kDigit = 11;
  const size_t n = ws.sort_key.size();
  ws.sort_key_tmp.resize(n);
  ws.sort_index_tmp.resize(n);
  for (int shift = 0; shift < bits; shift += kDigit) {
    ws.cell_count.assign((1 << kDigit) + 1, 0);
    for (const std::uint64_t k : ws.sort_key)
      ++ws.cell_count[((k >> shift) & ((1 << kDigit) - 1)) + 1];
    for (int d = 0; d < (1 << kDigit); ++d) ws.cell_count[d + 1] += ws.cell_count[d];
    for (size_t i = 0; i < n; ++i) {
      const int slot = ws.cell_count[(ws.sort_key[i] >> shift) & ((1 << kDigit) - 1)]++;
      ws.sort_key_tmp[slot] = ws.sort_key[i];
      ws.sort_index_tmp[slot] = ws.sort_index[i];
    }
    std::swap(ws.sort_key, ws.sort_key_tmp);
    std::swap(ws.sort_index, ws.sort_index_tmp);
  }
}

// The cell approximation (see the header).
constexpr double kCellsPerSigma = 2.5;  // aggregation cell side h = sigma / kCellsPerSigma

// Sorts the vertices by cell of side h, cells grouped by tile (2 x 2 x 2 cells): ws.sort_index
// in that order, ws.sort_key the keys, whose low 3 bits are the cell within its tile.
// Returns h, doubled in the unlikely case that the box is over 2^21 cells wide.
double sort_by_cell(const Positions& V, double h, SaliencyWorkspace& ws) {
  const int n = static_cast<int>(V.rows());
  const Eigen::RowVector3d lo = V.colwise().minCoeff();
  const Eigen::RowVector3d extent = V.colwise().maxCoeff() - lo;
  constexpr double kMaxCells = 1 << 21;  // per axis: the key's 3 x 20 tile bits + 3
  while (!((extent.array() / h).floor() < kMaxCells).all()) h *= 2;
  int bits[3];  // of the tile coordinates
  for (int c = 0; c < 3; ++c) {
    bits[c] = static_cast<int>(
        std::bit_width(static_cast<std::uint64_t>(std::floor(extent[c] / h)) >> 1));
  }
  ws.sort_key.resize(n);
  ws.sort_index.resize(n);
  for (int i = 0; i < n; ++i) {
    std::uint64_t tile = 0, sub = 0;
    for (int c = 2; c >= 0; --c) {
      const auto idx = std::min(static_cast<std::uint64_t>((V(i, c) - lo[c]) / h),
                                (std::uint64_t{2} << bits[c]) - 1);
      tile = (tile << bits[c]) | (idx >> 1);
      sub = (sub << 1) | (idx & 1);
    }
    ws.sort_key[i] = (tile << 3) | sub;
    ws.sort_index[i] = i;
  }
  radix_sort(bits[0] + bits[1] + bits[2] + 3, ws);
  return h;
}

// The sums over m candidate sources (positions p, counts n, sums c, first moments f
// scaled by -2) of their terms at the evaluation point e, with d = p - e, W the weight and
// grad_d W = -2 hw d (see approximate_gaussian): out[0] = sum n W, out[1] = sum (c W -
// 2 hw f . d), out[2 + i] = sum n hw d_i, out[5 + i] = sum c hw d_i. Branch-free, with
// kLanes partial sums per output kept in registers, so that it vectorises: inside the
// ball (u = exp(-a |d|^2) - kEdge > 0) W = u and hw = a exp(-a |d|^2), outside both 0,
// from the sign of u.
BLENDMETRIC_VECTOR_CLONES
void cell_sums(int m, double ex, double ey, double ez, double a, const double* __restrict px,
               const double* __restrict py, const double* __restrict pz, const double* __restrict n,
               const double* __restrict c, const double* __restrict fx, const double* __restrict fy,
               const double* __restrict fz, double* __restrict out) {
  constexpr int kLanes = 4;
  double acc[8][kLanes] = {};
  auto add = [&](int q, int lane) {
    const double dx = px[q] - ex, dy = py[q] - ey, dz = pz[q] - ez;
    const double d2 = dx * dx + dy * dy + dz * dz;
    // -a d2 >= -2 within the ball; beyond, W = 0 anyway: clamped (as (x - 3 + |x + 3|)
    // / 2) only to keep it finite.
    const double x = -a * d2;
    const double hg = half_exp(0.5 * (x - 3 + std::abs(x + 3)));  // exp(-a d2) / 2
    const double u = 2 * hg - kEdge;
    const double inside2 = 1 + std::copysign(1.0, u);  // 2 inside, 0 outside
    const double w = 0.5 * (u + std::abs(u)), hw = a * hg * inside2;
    const double nhw = n[q] * hw, chw = c[q] * hw;
    acc[0][lane] += n[q] * w;
    acc[1][lane] += c[q] * w + hw * (fx[q] * dx + fy[q] * dy + fz[q] * dz);
    acc[2][lane] += nhw * dx;
    acc[3][lane] += nhw * dy;
    acc[4][lane] += nhw * dz;
    acc[5][lane] += chw * dx;
    acc[6][lane] += chw * dy;
    acc[7][lane] += chw * dz;
  };
  int q = 0;
  for (; q + kLanes <= m; q += kLanes) {
    for (int lane = 0; lane < kLanes; ++lane) add(q + lane, lane);
  }
  for (int lane = 0; q < m; ++q, ++lane) add(q, lane);
  for (int i = 0; i < 8; ++i) out[i] = (acc[i][0] + acc[i][1]) + (acc[i][2] + acc[i][3]);
}

// G(C, sigma) by cells at every vertex, into out (sized N), with ws as scratch; C_lo / C_hi:
// the range of the finite curvatures.
void approximate_gaussian(const Positions& V, const Eigen::VectorXd& C, double sigma, double C_lo,
                          double C_hi, SaliencyWorkspace& ws, Eigen::VectorXd& out) {
  const int n = static_cast<int>(V.rows());
  sort_by_cell(V, sigma / kCellsPerSigma, ws);

  // Aggregate each cell: its evaluation point e (the centroid of all its vertices) and,
  // over its finite curvatures, the count, sum of C, centroid m and first moment
  // sum C (x - m) (the source).
  ws.box_start.clear();
  ws.tile_start.clear();
  for (int i = 0; i < n; ++i) {
    if (i > 0 && ws.sort_key[i] == ws.sort_key[i - 1]) continue;
    if (i == 0 || (ws.sort_key[i] >> 3) != (ws.sort_key[i - 1] >> 3)) {
      ws.tile_start.push_back(static_cast<int>(ws.box_start.size()));
    }
    ws.box_start.push_back(i);
  }
  const int num_cells = static_cast<int>(ws.box_start.size());
  const int num_tiles = static_cast<int>(ws.tile_start.size());
  ws.box_start.push_back(n);
  ws.tile_start.push_back(num_cells);
  ws.cell_point.resize(n, 3);  // rows [0, num_cells) used; n keeps the size across sigmas
  ws.source.resize(num_cells, 3);
  for (auto* b : {&ws.source_n, &ws.source_c, &ws.source_fx, &ws.source_fy, &ws.source_fz})
    b->resize(num_cells);
  int num_sources = 0;
  for (int cell = 0; cell < num_cells; ++cell) {
    const int begin = ws.box_start[cell], end = ws.box_start[cell + 1];
    Eigen::RowVector3d e = Eigen::RowVector3d::Zero(), m = Eigen::RowVector3d::Zero();
    double count = 0, sum = 0;
    for (int t = begin; t < end; ++t) {
      const int v = ws.sort_index[t];
      e += V.row(v);
      if (!std::isfinite(C[v])) continue;
      m += V.row(v);
      count += 1;
      sum += C[v];
    }
    ws.cell_point.row(cell) = e / (end - begin);
    if (count == 0) continue;
    m /= count;
    double f[3] = {0, 0, 0};
    for (int t = begin; t < end; ++t) {
      const int v = ws.sort_index[t];
      if (!std::isfinite(C[v])) continue;
      for (int c = 0; c < 3; ++c) f[c] += C[v] * (V(v, c) - m[c]);
    }
    ws.source.row(num_sources) = m;
    ws.source_n[num_sources] = count;
    ws.source_c[num_sources] = sum;
    ws.source_fx[num_sources] = -2 * f[0];  // as cell_sums takes them
    ws.source_fy[num_sources] = -2 * f[1];
    ws.source_fz[num_sources] = -2 * f[2];
    ++num_sources;
  }
  ws.source.conservativeResize(num_sources, 3);

  // Evaluate G and its gradient at each cell's point from the sources within the ball,
  // and extrapolate linearly to the cell's vertices. With d = m - e: weight W =
  // exp(-a |d|^2) - kEdge for |d| < 2 sigma, else 0 (continuous at the edge, as on the
  // exact path). A source adds n W to the denominator and c W + f . grad_d W to the
  // numerator (the first-order Taylor expansion of its vertices' weights about its
  // centroid); their gradients in e are -n grad_d W and -c grad_d W.
  const double a = 1 / (2 * sigma * sigma), outer = 2 * sigma;
  // Grid cells of a quarter of the query radius: the cells a query scans exceed its
  // ball less than with larger ones (the grid's rows are contiguous, so more cells cost
  // little).
  ws.source_grid.build(ws.source, outer / 4);
  // One query per tile gathers the candidates of all its cells (as in exact_sums): first
  // their indices (one store per point the query scans, about twice as many as it
  // keeps), then the terms of the kept ones.
  ws.cand_j.resize(num_sources);
  for (auto* b : {&ws.cand_x, &ws.cand_y, &ws.cand_z, &ws.cand_n, &ws.cand_c, &ws.cand_fx,
                  &ws.cand_fy, &ws.cand_fz}) {
    b->resize(num_sources);
  }
  int* cj = ws.cand_j.data();
  double *px = ws.cand_x.data(), *py = ws.cand_y.data(), *pz = ws.cand_z.data();
  double *cn = ws.cand_n.data(), *cc = ws.cand_c.data(), *fx = ws.cand_fx.data(),
         *fy = ws.cand_fy.data(), *fz = ws.cand_fz.data();
  const double* S = ws.source.data();  // row-major
  for (int tile = 0; tile < num_tiles; ++tile) {
    const int first = ws.tile_start[tile], last = ws.tile_start[tile + 1];
    Eigen::RowVector3d centre;
    const double rho = bounding_ball(ws.cell_point.middleRows(first, last - first), centre);
    const int m = ws.source_grid.compact_within(
        centre, (outer + rho) * (1 + 1e-12), [](int) { return true; }, cj);
    for (int q = 0; q < m; ++q) {
      const int j = cj[q];
      px[q] = S[3 * j];
      py[q] = S[3 * j + 1];
      pz[q] = S[3 * j + 2];
      cn[q] = ws.source_n[j];
      cc[q] = ws.source_c[j];
      fx[q] = ws.source_fx[j];
      fy[q] = ws.source_fy[j];
      fz[q] = ws.source_fz[j];
    }
    for (int cell = first; cell < last; ++cell) {
      const double ex = ws.cell_point(cell, 0), ey = ws.cell_point(cell, 1),
                   ez = ws.cell_point(cell, 2);
      double sums[8];
      cell_sums(m, ex, ey, ez, a, px, py, pz, cn, cc, fx, fy, fz, sums);
      const double den = sums[0];
      double g0 = 0, grad[3] = {0, 0, 0};
      if (den > 0) {
        // grad G = (grad num - G grad den) / den, grad num = 2 sum c hw d, grad den =
        // 2 sum n hw d.
        g0 = sums[1] / den;
        for (int i = 0; i < 3; ++i) grad[i] = 2 * (sums[5 + i] - g0 * sums[2 + i]) / den;
      }
      for (int t = ws.box_start[cell]; t < ws.box_start[cell + 1]; ++t) {
        const int v = ws.sort_index[t];
        const double g =
            g0 + grad[0] * (V(v, 0) - ex) + grad[1] * (V(v, 1) - ey) + grad[2] * (V(v, 2) - ez);
        // A weighted mean lies within the range of the values averaged.
        out[v] = den > 0 ? std::clamp(g, C_lo, C_hi) : 0.0;
      }
    }
  }
}

}  // namespace

double saliency_epsilon(const Positions& V) {
  if (V.rows() == 0) return 0.0;
  return 0.003 * (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

void centre_surround_maps(const Positions& V, const Eigen::VectorXd& mean_curvature,
                          const SaliencyOptions& options, Eigen::MatrixXd& maps,
                          SaliencyWorkspace* workspace) {
  SaliencyWorkspace local;
  SaliencyWorkspace& ws = workspace ? *workspace : local;
  const Eigen::Index n = V.rows();
  if (mean_curvature.size() != n) {
    throw std::invalid_argument("mesh saliency: " + std::to_string(mean_curvature.size()) +
                                " curvature values for " + std::to_string(n) + " vertices");
  }
  if (!V.allFinite()) throw std::invalid_argument("mesh saliency: non-finite vertex position");
  if (std::isnan(options.max_exact_neighbours)) {
    throw std::invalid_argument("mesh saliency: max_exact_neighbours is NaN");
  }
  distinct_multipliers(options.scales, ws.sigmas, ws.centre_index, ws.surround_index);
  const int num_scales = static_cast<int>(options.scales.size());
  maps.setZero(n, num_scales);
  ws.num_exact = static_cast<int>(ws.sigmas.size());
  ws.mean_neighbours.assign(ws.sigmas.size(), std::numeric_limits<double>::quiet_NaN());
  const double epsilon = options.epsilon > 0 ? options.epsilon : saliency_epsilon(V);
  if (n == 0 || num_scales == 0 || !(epsilon > 0) || !std::isfinite(epsilon)) return;

  const int K = static_cast<int>(ws.sigmas.size());
  ws.half_of.assign(K, -1);
  for (int k = 0; k < K; ++k) {
    for (int m = k + 1; m < K; ++m) {
      if (ws.sigmas[m] == 2 * ws.sigmas[k]) ws.half_of[k] = m;
    }
  }
  ws.r2.resize(K);
  ws.a.resize(K);
  ws.shell_start.resize(K + 1);
  for (int k = 0; k < K; ++k) {
    const double sigma = ws.sigmas[k] * epsilon;
    ws.r2[k] = 4 * sigma * sigma;  // the ball |x - v| < 2 sigma
    ws.a[k] = 1 / (2 * sigma * sigma);
  }
  double radius = 2 * ws.sigmas[K - 1] * epsilon;
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  double C_lo = std::numeric_limits<double>::infinity(), C_hi = -C_lo;
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!std::isfinite(mean_curvature[v])) continue;
    C_lo = std::min(C_lo, mean_curvature[v]);
    C_hi = std::max(C_hi, mean_curvature[v]);
  }
  const double max_abs_c = C_lo <= C_hi ? std::max(-C_lo, C_hi) : 0.0;

  // Work in cell order ("rank" = position in cell_order), so that the vertices a query
  // touches, and the accumulators it updates, lie close together in memory. The cell size
  // only affects speed; its floor keeps the grids' cell indices in range.
  // The switch: the sigmas whose balls hold at most max_exact_neighbours vertices on
  // average (a ball never holds more than n) are exact; they are a prefix of `sigmas`.
  if (static_cast<double>(n) > options.max_exact_neighbours) {
    bin_by_rank(V, mean_curvature, std::max(radius, 1e-9 * diagonal), ws);
    estimate_mean_neighbours(radius, ws);
    while (ws.num_exact > 0 && ws.mean_neighbours[ws.num_exact - 1] > options.max_exact_neighbours)
      --ws.num_exact;
  }
  const int num_exact = ws.num_exact;
  ws.gaussian.resize(K, n);
  auto exact_part = [&] {
    // Cells smaller than the radius: a cell's query (radius + the cell's radius) then
    // yields fewer candidates per member.
    radius = 2 * ws.sigmas[num_exact - 1] * epsilon;
    bin_by_rank(V, mean_curvature, std::max(radius * kExactCellPerRadius, 1e-9 * diagonal), ws);
    exact_sums(num_exact, radius, ws);
    // Back to vertex order.
    for (Eigen::Index r = 0; r < n; ++r) {
      const int v = ws.cell_order[r];
      for (int k = 0; k < num_exact; ++k) {
        const double* sr = ws.sums.data() + 2 * (static_cast<size_t>(num_exact) * r + k);
        ws.gaussian(k, v) = sr[1] > 0 ? sr[0] / sr[1] : 0.0;
      }
    }
  };
  // Tasks: the exact sums (the longest, first), then one per sigma by cells, each with
  // its own scratch and output when they may run at once.
  const int num_cells = K - num_exact, first = num_exact > 0 ? 1 : 0;
  const bool apart = options.runner && options.runner->threads() > 1 && first + num_cells > 1;
  if (static_cast<int>(ws.cell_parts.size()) < num_cells) ws.cell_parts.resize(num_cells);
  ws.cell_rows.resize(num_cells);
  auto task = [&](int t) {
    if (t < first) return exact_part();
    const int i = t - first;
    ws.cell_rows[i].resize(n);
    approximate_gaussian(V, mean_curvature, ws.sigmas[num_exact + i] * epsilon, C_lo, C_hi,
                         apart ? ws.cell_parts[i] : ws, ws.cell_rows[i]);
  };
  if (apart) {
    options.runner->run(first + num_cells, task);
  } else {
    for (int t = 0; t < first + num_cells; ++t) task(t);
  }
  for (int i = 0; i < num_cells; ++i) ws.gaussian.row(num_exact + i) = ws.cell_rows[i].transpose();
  const double floor = kRoundOff * max_abs_c;
  for (Eigen::Index v = 0; v < n; ++v) {
    const double* g = ws.gaussian.col(v).data();
    for (int s = 0; s < num_scales; ++s) {
      const double d = std::abs(g[ws.centre_index[s]] - g[ws.surround_index[s]]);
      maps(v, s) = d > floor ? d : 0.0;
    }
  }
}

double suppress_saliency_map(const MeshTopology& topo, Eigen::Ref<Eigen::VectorXd> map,
                             SaliencyWorkspace* workspace, double prominence) {
  const int n = static_cast<int>(map.size());
  if (topo.num_vertices != n) {
    throw std::invalid_argument("mesh saliency: topology of " + std::to_string(topo.num_vertices) +
                                " vertices for a map of " + std::to_string(n));
  }
  if (!(prominence >= 0) || !std::isfinite(prominence)) {
    throw std::invalid_argument("mesh saliency: prominence must be finite and >= 0");
  }
  if (n == 0) return 0.0;
  const double lo = map.minCoeff(), hi = map.maxCoeff();
  if (!(hi > lo)) {
    map.setZero();
    return 0.0;
  }
  int global = 0;  // the lowest-index vertex attaining the maximum
  while (map[global] != hi) ++global;
  map = (map.array() - lo) / (hi - lo);

  SaliencyWorkspace local;
  SaliencyWorkspace& ws = workspace ? *workspace : local;
  const double* s = map.data();
  // The strict total order of the header: u above v.
  auto above = [s](int u, int v) { return s[u] > s[v] || (s[u] == s[v] && u < v); };
  // mark[v] = 1 for a vertex with no 1-ring neighbour above it (exactly one end of an
  // edge is above the other), then the stamp of the last search that reached it.
  std::vector<int>& mark = ws.component;
  mark.assign(n, 1);
  for (const auto& [a, b] : topo.edges) {
    // Branch-free (the comparisons are unpredictable): the end below loses its mark.
    const int a_above = (s[a] > s[b]) | ((s[a] == s[b]) & (a < b));
    mark[a] &= a_above;
    mark[b] &= 1 - a_above;
  }
  const auto& offsets = topo.vertex_edge_offsets;
  std::vector<int>& maxima = ws.stack;
  maxima.clear();
  for (int v = 0; v < n; ++v) {
    if (mark[v] == 1 && offsets[v] < offsets[v + 1] && s[v] > 0 && v != global) maxima.push_back(v);
  }
  std::fill(mark.begin(), mark.end(), -1);
  auto other = [&](int v, int e) {
    const auto& ab = topo.edges[topo.vertex_edges[e]];
    return ab[0] == v ? ab[1] : ab[0];
  };
  // Each maximum's persistence p, capped at the prominence (weight min(1, p / prominence);
  // with prominence 0, 1 for p > 0). First by local searches: the vertices above floor =
  // max(0, s_v - prominence) connected to v are searched for one above v, in any order
  // (none: the peak stands at least s_v - floor above its surroundings, the common case),
  // and only if there is one, again as a priority flood, highest first, until it pops a
  // vertex above v: the lowest value popped before is the saddle where v's peak joins a
  // higher one. (Vertices >= s_v are searched too: with prominence 0, the plateau of v,
  // where a vertex above it may lie.) Each search stamps the vertices it reaches. The
  // searches have a budget of vertex visits: a map that needs more (many small maxima in
  // a wide region within `prominence` of each other, e.g. noise below it) takes the
  // global sweep instead, the same persistences in O(N log N).
  auto& frontier = ws.flood;
  int stamp = -1;
  auto enter = [&](int w, int v, double floor) {
    if (mark[w] == stamp || !(s[w] > floor || s[w] >= s[v])) return false;
    mark[w] = stamp;
    return true;
  };
  auto weight_of = [&](double persistence) {
    return prominence > 0 ? std::min(1.0, persistence / prominence) : (persistence > 0 ? 1.0 : 0.0);
  };
  const std::int64_t budget = 2 * static_cast<std::int64_t>(n) + 1024;
  std::int64_t visits = 0;
  std::vector<double>& weights = ws.maximum_weights;
  weights.assign(maxima.size(), 0.0);
  bool searched = true;
  for (size_t i = 0; i < maxima.size() && searched; ++i) {
    const int v = maxima[i];
    const double floor = std::max(0.0, s[v] - prominence);
    bool found = false;
    frontier.assign(1, {s[v], v});
    mark[v] = ++stamp;
    while (!frontier.empty() && !found && (searched = ++visits <= budget)) {
      const int u = frontier.back().second;
      frontier.pop_back();
      found = above(u, v);
      for (int e = offsets[u]; e < offsets[u + 1] && !found; ++e) {
        const int w = other(u, e);
        if (enter(w, v, floor)) frontier.push_back({s[w], w});
      }
    }
    double saddle = floor;
    if (found) {
      frontier.assign(1, {s[v], v});
      mark[v] = ++stamp;
      double level = s[v];
      while (!frontier.empty() && (searched = ++visits <= budget)) {
        std::pop_heap(frontier.begin(), frontier.end());
        const int u = frontier.back().second;
        frontier.pop_back();
        if (above(u, v)) {
          saddle = level;
          break;
        }
        level = std::min(level, s[u]);
        for (int e = offsets[u]; e < offsets[u + 1]; ++e) {
          const int w = other(u, e);
          if (!enter(w, v, floor)) continue;
          frontier.push_back({s[w], w});
          std::push_heap(frontier.begin(), frontier.end());
        }
      }
    }
    // Not found: p >= s_v - floor, which counts fully (with prominence 0 the search kept
    // to v's plateau: p > 0). Found with prominence 0: a vertex above v on v's plateau, p = 0.
    const double persistence = !found           ? (prominence > 0 ? s[v] - floor : s[v])
                               : prominence > 0 ? s[v] - saddle
                                                : 0.0;
    weights[i] = weight_of(persistence);
  }
  if (!searched) {
    // The sweep: vertices from the highest down; each joins the components of its
    // neighbours already swept, and where two meet, the one whose peak is lower dies at
    // this vertex's value (its peak's persistence); a component alive at the end has its
    // peak's value (down to 0). A component's root is its peak.
    ++ws.suppression_sweeps;
    // (-s, index) ascending is the order of `above`; pairs sort faster than indices.
    auto& order = ws.sweep_order;
    order.resize(static_cast<size_t>(n));
    for (int v = 0; v < n; ++v) order[static_cast<size_t>(v)] = {-s[v], v};
    std::sort(order.begin(), order.end());
    std::vector<int>& parent = ws.component;  // the marks are no longer needed
    parent.assign(static_cast<size_t>(n), -1);
    std::vector<double>& persistence = ws.sweep_persistence;
    persistence.assign(static_cast<size_t>(n), -1.0);
    auto find = [&](int v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const auto& [negative, u] : order) {
      if (offsets[u] == offsets[u + 1]) continue;
      parent[u] = u;
      for (int e = offsets[u]; e < offsets[u + 1]; ++e) {
        const int w = other(u, e);
        if (parent[w] < 0) continue;  // below u: not swept yet
        const int a = find(u), b = find(w);
        if (a == b) continue;
        const int young = above(a, b) ? b : a;
        persistence[young] = s[young] - s[u];
        parent[young] = young == a ? b : a;
      }
    }
    for (size_t i = 0; i < maxima.size(); ++i) {
      const int v = maxima[i];
      weights[i] = weight_of(persistence[v] >= 0 ? persistence[v] : s[v]);
    }
  }
  double sum = 0, count = 0;
  for (size_t i = 0; i < maxima.size(); ++i) {
    sum += weights[i] * s[maxima[i]];
    count += weights[i];
  }
  const double m = sum / std::max(1.0, count);
  const double weight = (1 - m) * (1 - m);
  map *= weight;
  return weight;
}

void mesh_saliency(const Positions& V, const MeshTopology& topo,
                   const Eigen::VectorXd& mean_curvature, const SaliencyOptions& options,
                   Eigen::VectorXd& saliency, SaliencyWorkspace* workspace) {
  if (topo.num_vertices != V.rows()) {
    throw std::invalid_argument("mesh saliency: topology of " + std::to_string(topo.num_vertices) +
                                " vertices for " + std::to_string(V.rows()) + " positions");
  }
  SaliencyWorkspace local;
  SaliencyWorkspace& ws = workspace ? *workspace : local;
  centre_surround_maps(V, mean_curvature, options, ws.centre_surround, &ws);
  ws.scale_maps = ws.centre_surround;
  ws.scale_weights.assign(ws.scale_maps.cols(), 1.0);
  if (options.nonlinear_suppression) {
    // The maps are independent: with a runner, each with its own scratch at once.
    const int num_maps = static_cast<int>(ws.scale_maps.cols());
    const bool apart = options.runner && options.runner->threads() > 1 && num_maps > 1;
    if (apart && static_cast<int>(ws.cell_parts.size()) < num_maps) ws.cell_parts.resize(num_maps);
    auto suppress = [&](int s) {
      ws.scale_weights[s] =
          suppress_saliency_map(topo, ws.scale_maps.col(s), apart ? &ws.cell_parts[s] : &ws,
                                options.suppression_prominence);
    };
    if (apart) {
      options.runner->run(num_maps, suppress);
    } else {
      for (int s = 0; s < num_maps; ++s) suppress(s);
    }
  }
  saliency = ws.scale_maps.rowwise().sum();
}

}  // namespace blendmetric
