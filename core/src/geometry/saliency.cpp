#include "blendmetric/geometry/saliency.h"

#include <algorithm>
#include <bit>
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

// exp(x) for x in [-700, 0], within a few ulp of std::exp, branch-free so that loops over
// it vectorise (std::exp is an opaque call). x = n ln2 + r with n integer, |r| <= ln2 / 2;
// exp(r) by its Taylor polynomial of degree 12 (truncation < 2e-16); 2^n built in the
// exponent bits.
inline double exp_nonpositive(double x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShifter = 0x1.8p52;  // adding it rounds to an integer in the low bits
  const double t = x * kLog2e + kShifter;
  const double n = t - kShifter;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double p = 1.0 / 479001600;
  p = p * r + 1.0 / 39916800;
  p = p * r + 1.0 / 3628800;
  p = p * r + 1.0 / 362880;
  p = p * r + 1.0 / 40320;
  p = p * r + 1.0 / 5040;
  p = p * r + 1.0 / 720;
  p = p * r + 1.0 / 120;
  p = p * r + 1.0 / 24;
  p = p * r + 1.0 / 6;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const std::uint64_t scale = (std::bit_cast<std::uint64_t>(t) + 1023) << 52;
  return p * std::bit_cast<double>(scale);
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

// Adds vertex i's terms to num/den: its own (weight 1 at every sigma) and, for each
// candidate j > i within the largest ball, w = exp(-|x_j - x_i|^2 / (2 sigma^2)) at every
// sigma whose ball holds j, to both i and j.
void accumulate_vertex(int i, const Positions& V, const double* value, const double* mask,
                       double r2_max, SaliencyWorkspace& ws) {
  const int K = static_cast<int>(ws.r2.size());
  const double ci = value[i], mi = mask[i];
  double* num_i = ws.num.col(i).data();
  double* den_i = ws.den.col(i).data();
  for (int k = 0; k < K; ++k) {
    num_i[k] += ci;
    den_i[k] += mi;
  }
  const int num_cand = static_cast<int>(ws.cand_j.size());
  const double px = V(i, 0), py = V(i, 1), pz = V(i, 2);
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
  int* shell = ws.nb_shell.data();
  int count = 0;
  for (int q = 0; q < num_cand; ++q) {
    at[count] = q;
    count += (cj[q] > i) & (d2[q] < r2_max);
  }
  int* start = ws.shell_start.data();  // K + 1 entries
  std::fill(start, start + K + 1, 0);
  for (int p = 0; p < count; ++p) {
    int s = 0;
    for (int k = 0; k + 1 < K; ++k) s += d2[at[p]] >= ws.r2[k];
    shell[p] = s;
    ++start[s + 1];
  }
  for (int k = 0; k < K; ++k) start[k + 1] += start[k];
  double *sd2 = ws.nb_d2.data(), *sc = ws.nb_c.data(), *sm = ws.nb_m.data(), *w = ws.nb_w.data();
  int* sj = ws.nb_j.data();
  for (int p = 0; p < count; ++p) {
    const int slot = start[shell[p]]++;
    const int q = at[p], j = cj[q];
    sd2[slot] = d2[q];
    sj[slot] = j;
    sc[slot] = value[j];
    sm[slot] = mask[j];
  }
  // start[k] is now the end of shell k: the partners in the ball of sigma k are [0, start[k]).
  for (int k = 0; k < K; ++k) {
    const int end = start[k];
    const double ak = ws.a[k];
    for (int p = 0; p < end; ++p) w[p] = exp_nonpositive(-sd2[p] * ak);  // in (-2, 0]
    double sum_wc = 0, sum_w = 0;
    for (int p = 0; p < end; ++p) {
      sum_wc += w[p] * sc[p];
      sum_w += w[p] * sm[p];
      ws.num(k, sj[p]) += w[p] * ci;
      ws.den(k, sj[p]) += w[p] * mi;
    }
    num_i[k] += sum_wc;
    den_i[k] += sum_w;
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
  // The grid's cell size only affects speed; the floor keeps its cell indices in range.
  ws.grid.build(V, std::max(radius, 1e-9 * diagonal));
  bin_vertices(V, std::max(radius, 1e-9 * diagonal), ws);

  // Sanitised curvature: value and weight mask (0 for a missing, non-finite value).
  ws.value.resize(n);
  ws.mask.resize(n);
  double max_abs_c = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double c = mean_curvature[i];
    const bool ok = std::isfinite(c);
    ws.value[i] = ok ? c : 0.0;
    ws.mask[i] = ok ? 1.0 : 0.0;
    if (ok) max_abs_c = std::max(max_abs_c, std::abs(c));
  }
  const double* value = ws.value.data();
  const double* mask = ws.mask.data();

  // num(k, v) / den(k, v) accumulate sum w C and sum w over the ball of sigma k. Each pair
  // {i, j} is weighted once, from its lower index, and added to both ends (the weight is
  // symmetric).
  ws.num.setZero(K, n);
  ws.den.setZero(K, n);
  const int num_cells = static_cast<int>(ws.cell_start.size()) - 1;
  for (int cell = 0; cell < num_cells; ++cell) {
    // One query serves every vertex of the cell: a partner within `radius` of a member
    // lies within radius + rho of the members' box centre c (triangle inequality).
    const int* members = ws.cell_order.data() + ws.cell_start[cell];
    const int num_members = ws.cell_start[cell + 1] - ws.cell_start[cell];
    Eigen::RowVector3d lo = V.row(members[0]), hi = lo;
    for (int t = 1; t < num_members; ++t) {
      lo = lo.cwiseMin(V.row(members[t]));
      hi = hi.cwiseMax(V.row(members[t]));
    }
    const Eigen::RowVector3d c = 0.5 * (lo + hi);
    double rho2 = 0;
    for (int t = 0; t < num_members; ++t)
      rho2 = std::max(rho2, (V.row(members[t]) - c).squaredNorm());
    ws.cand_j.clear();
    ws.cand_x.clear();
    ws.cand_y.clear();
    ws.cand_z.clear();
    // (The factor covers the rounding of the grid's distance test.)
    ws.grid.for_each_within(c, (radius + std::sqrt(rho2)) * (1 + 1e-12), [&](int j, double) {
      ws.cand_j.push_back(j);
      ws.cand_x.push_back(V(j, 0));
      ws.cand_y.push_back(V(j, 1));
      ws.cand_z.push_back(V(j, 2));
    });
    const int num_cand = static_cast<int>(ws.cand_j.size());
    if (static_cast<int>(ws.nb_d2.size()) < num_cand) {
      for (auto* b : {&ws.cand_d2, &ws.nb_d2, &ws.nb_c, &ws.nb_m, &ws.nb_w}) b->resize(num_cand);
      ws.nb_at.resize(num_cand);
      ws.nb_j.resize(num_cand);
      ws.nb_shell.resize(num_cand);
    }
    for (int t = 0; t < num_members; ++t) {
      accumulate_vertex(members[t], V, value, mask, r2_max, ws);
    }
  }
  ws.gaussian.resize(K, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < K; ++k) {
      ws.gaussian(k, i) = ws.den(k, i) > 0 ? ws.num(k, i) / ws.den(k, i) : 0.0;
    }
  }
  const double floor = kRoundOff * max_abs_c;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* g = ws.gaussian.col(i).data();
    for (int s = 0; s < num_scales; ++s) {
      const double d = std::abs(g[ws.centre_index[s]] - g[ws.surround_index[s]]);
      maps(i, s) = d > floor ? d : 0.0;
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
