#include "blendmetric/geometry/saliency.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace blendmetric {
namespace {

// Centre-surround differences at most this fraction of max|C| are averaging round-off.
constexpr double kRoundOff = 1e-10;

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

// exp(x) for x in [-2, 0] (the Gaussian inside its 2-sigma ball), relative error < 3e-15,
// branch-free so that loops over it vectorise (std::exp is an opaque call):
// exp(x) = (e^(-1/8) exp(y))^8 with y = x / 8 + 1 / 8 in [-1/8, 1/8], exp(y) by its Taylor
// polynomial of degree 9 (truncation < 3e-16, amplified 8 times by the squarings).
inline double exp_gaussian(double x) {
  const double y = x * 0.125 + 0.125;
  double p = 1.0 / 362880;
  p = p * y + 1.0 / 40320;
  p = p * y + 1.0 / 5040;
  p = p * y + 1.0 / 720;
  p = p * y + 1.0 / 120;
  p = p * y + 1.0 / 24;
  p = p * y + 1.0 / 6;
  p = p * y + 0.5;
  p = p * y + 1.0;
  p = p * y + 1.0;
  p *= 0.88249690258459540286;  // e^(-1/8)
  p *= p;
  p *= p;
  return p * p;
}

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

// Adds the terms of the vertex of rank r (all indices below are ranks) to num/den: its
// own (weight 1 at every sigma) and, for each candidate j > r closer than 2 x the largest
// sigma, w = exp(-|x_j - x_r|^2 / (2 sigma^2)) at every sigma whose ball holds j, to both
// r and j.
void accumulate_vertex(int r, int num_cand, double r2_max, SaliencyWorkspace& ws) {
  const int K = static_cast<int>(ws.r2.size());
  const double cr = ws.value[r], mr = ws.mask[r];
  double* num_r = ws.num.col(r).data();
  double* den_r = ws.den.col(r).data();
  for (int k = 0; k < K; ++k) {
    num_r[k] += cr;
    den_r[k] += mr;
  }
  const double px = ws.P(r, 0), py = ws.P(r, 1), pz = ws.P(r, 2);
  const double *cx = ws.cand_x.data(), *cy = ws.cand_y.data(), *cz = ws.cand_z.data();
  double* d2 = ws.cand_d2.data();
  for (int q = 0; q < num_cand; ++q) {
    const double dx = cx[q] - px, dy = cy[q] - py, dz = cz[q] - pz;
    d2[q] = dx * dx + dy * dy + dz * dz;
  }
  // Partners, compacted without branches; then counting-sorted by shell (the smallest
  // sigma whose ball holds them), so that the partners of sigma k are a prefix.
  const int* cj = ws.cand_j.data();
  int* at = ws.nb_at.data();
  double* pd2 = ws.nb_w.data();  // scratch until the weights
  int count = 0;
  for (int q = 0; q < num_cand; ++q) {
    at[count] = q;
    pd2[count] = d2[q];
    count += (cj[q] > r) & (d2[q] < r2_max);
  }
  int* shell = ws.nb_shell.data();
  for (int p = 0; p < count; ++p) {
    int sh = 0;
    for (int k = 0; k + 1 < K; ++k) sh += pd2[p] >= ws.r2[k];
    shell[p] = sh;
  }
  int* start = ws.shell_start.data();  // K + 1 entries
  std::fill(start, start + K + 1, 0);
  for (int p = 0; p < count; ++p) ++start[shell[p] + 1];
  for (int k = 0; k < K; ++k) start[k + 1] += start[k];
  double *sd2 = ws.nb_d2.data(), *sc = ws.nb_c.data(), *sm = ws.nb_m.data(), *w = ws.nb_w.data();
  int* sj = ws.nb_j.data();
  for (int p = 0; p < count; ++p) {
    const int slot = start[shell[p]]++;
    const int j = cj[at[p]];
    sd2[slot] = pd2[p];
    sj[slot] = j;
    sc[slot] = ws.value[j];
    sm[slot] = ws.mask[j];
  }
  // start[k] is now the end of shell k: the partners in the ball of sigma k are [0, start[k]).
  for (int k = 0; k < K; ++k) {
    const int end = start[k];
    const double ak = ws.a[k];
    for (int p = 0; p < end; ++p) w[p] = exp_gaussian(-sd2[p] * ak);  // in (-2, 0]
    double sum_wc = 0, sum_w = 0;
    for (int p = 0; p < end; ++p) {
      sum_wc += w[p] * sc[p];
      sum_w += w[p] * sm[p];
      ws.num(k, sj[p]) += w[p] * cr;
      ws.den(k, sj[p]) += w[p] * mr;
    }
    num_r[k] += sum_wc;
    den_r[k] += sum_w;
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
  distinct_multipliers(options.scales, ws.sigmas, ws.centre_index, ws.surround_index);
  const int num_scales = static_cast<int>(options.scales.size());
  maps.setZero(n, num_scales);
  const double epsilon = options.epsilon > 0 ? options.epsilon : saliency_epsilon(V);
  if (n == 0 || num_scales == 0 || !(epsilon > 0) || !std::isfinite(epsilon)) return;

  const int K = static_cast<int>(ws.sigmas.size());
  ws.r2.resize(K);
  ws.a.resize(K);
  ws.shell_start.resize(K + 1);
  for (int k = 0; k < K; ++k) {
    const double sigma = ws.sigmas[k] * epsilon;
    ws.r2[k] = 4 * sigma * sigma;  // the ball |x - v| < 2 sigma
    ws.a[k] = 1 / (2 * sigma * sigma);
  }
  const double radius = 2 * ws.sigmas[K - 1] * epsilon, r2_max = ws.r2[K - 1];
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  // Work in cell order ("rank" = position in cell_order), so that the vertices a query
  // touches, and the accumulators it updates, lie close together in memory. The cell size
  // only affects speed; its floor keeps the grids' cell indices in range.
  const double cell_size = std::max(radius, 1e-9 * diagonal);
  bin_vertices(V, cell_size, ws);
  ws.P.resize(n, 3);
  ws.value.resize(n);
  ws.mask.resize(n);
  double max_abs_c = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    const int v = ws.cell_order[r];
    ws.P.row(r) = V.row(v);
    // A non-finite curvature is missing: value 0 with weight 0.
    const double c = mean_curvature[v];
    const bool ok = std::isfinite(c);
    ws.value[r] = ok ? c : 0.0;
    ws.mask[r] = ok ? 1.0 : 0.0;
    if (ok) max_abs_c = std::max(max_abs_c, std::abs(c));
  }
  ws.grid.build(ws.P, cell_size);

  // num(k, r) / den(k, r) accumulate sum w C and sum w over the ball of sigma k. Each pair
  // is weighted once, from its lower rank, and added to both ends (w is symmetric).
  ws.num.setZero(K, n);
  ws.den.setZero(K, n);
  // A query yields at most n points: with buffers of n the loops below need no bounds
  // checks, and can store unconditionally and advance by a test (no branch).
  for (auto* b :
       {&ws.cand_x, &ws.cand_y, &ws.cand_z, &ws.cand_d2, &ws.nb_d2, &ws.nb_c, &ws.nb_m, &ws.nb_w})
    b->resize(n);
  for (auto* b : {&ws.cand_j, &ws.nb_at, &ws.nb_j, &ws.nb_shell}) b->resize(n);
  int* cand_j = ws.cand_j.data();
  double *cand_x = ws.cand_x.data(), *cand_y = ws.cand_y.data(), *cand_z = ws.cand_z.data();
  const int num_cells = static_cast<int>(ws.cell_start.size()) - 1;
  for (int cell = 0; cell < num_cells; ++cell) {
    // One query serves every vertex of the cell: a partner within `radius` of a member
    // lies within radius + rho of the members' box centre c (triangle inequality). Ranks
    // below the cell's are skipped: those pairs were done from their lower end.
    const int begin = ws.cell_start[cell], end = ws.cell_start[cell + 1];
    const auto members = ws.P.middleRows(begin, end - begin);
    const Eigen::RowVector3d c =
        0.5 * (members.colwise().minCoeff() + members.colwise().maxCoeff());
    const double rho = std::sqrt((members.rowwise() - c).rowwise().squaredNorm().maxCoeff());
    int num_cand = 0;
    // (The factor covers the rounding of the grid's distance test.)
    ws.grid.for_each_within(c, (radius + rho) * (1 + 1e-12), [&](int j, double) {
      cand_j[num_cand] = j;
      cand_x[num_cand] = ws.P(j, 0);
      cand_y[num_cand] = ws.P(j, 1);
      cand_z[num_cand] = ws.P(j, 2);
      num_cand += j >= begin;
    });
    for (int r = begin; r < end; ++r) accumulate_vertex(r, num_cand, r2_max, ws);
  }
  // Back to vertex order.
  ws.gaussian.resize(K, n);
  const double floor = kRoundOff * max_abs_c;
  for (Eigen::Index r = 0; r < n; ++r) {
    const int v = ws.cell_order[r];
    double* g = ws.gaussian.col(v).data();
    for (int k = 0; k < K; ++k) g[k] = ws.den(k, r) > 0 ? ws.num(k, r) / ws.den(k, r) : 0.0;
    for (int s = 0; s < num_scales; ++s) {
      const double d = std::abs(g[ws.centre_index[s]] - g[ws.surround_index[s]]);
      maps(v, s) = d > floor ? d : 0.0;
    }
  }
}

double suppress_saliency_map(const MeshTopology& topo, Eigen::Ref<Eigen::VectorXd> map,
                             SaliencyWorkspace* workspace) {
  const int n = static_cast<int>(map.size());
  if (topo.num_vertices != n) {
    throw std::invalid_argument("mesh saliency: topology of " + std::to_string(topo.num_vertices) +
                                " vertices for a map of " + std::to_string(n));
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
  // component[v]: first 1 where v has a larger 1-ring neighbour (one pass over the edges);
  // then -1 for a vertex that is no local maximum, -2 for one not yet given its plateau,
  // >= 0 the plateau's label.
  std::vector<int>& component = ws.component;
  component.assign(n, 0);
  for (const auto& [a, b] : topo.edges) {
    component[a] |= map[a] < map[b];
    component[b] |= map[b] < map[a];
  }
  const auto& offsets = topo.vertex_edge_offsets;
  for (int v = 0; v < n; ++v) {
    const bool is_max = component[v] == 0 && offsets[v] < offsets[v + 1] && map[v] > 0;
    component[v] = is_max ? -2 : -1;
  }
  auto other = [&](int v, int e) {
    const auto& ab = topo.edges[topo.vertex_edges[e]];
    return ab[0] == v ? ab[1] : ab[0];
  };
  double sum = 0;
  int count = 0, label = 0;
  std::vector<int>& stack = ws.stack;
  for (int v = 0; v < n; ++v) {
    if (component[v] != -2) continue;
    bool contains_global = false;
    stack.assign(1, v);
    component[v] = label;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      contains_global |= u == global;
      for (int e = offsets[u]; e < offsets[u + 1]; ++e) {
        const int w = other(u, e);
        if (component[w] == -2) {
          component[w] = label;
          stack.push_back(w);
        }
      }
    }
    ++label;
    if (!contains_global) {
      sum += map[v];
      ++count;
    }
  }
  const double m = count ? sum / count : 0.0;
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
    for (Eigen::Index s = 0; s < ws.scale_maps.cols(); ++s) {
      ws.scale_weights[s] = suppress_saliency_map(topo, ws.scale_maps.col(s), &ws);
    }
  }
  saliency = ws.scale_maps.rowwise().sum();
}

}  // namespace blendmetric
