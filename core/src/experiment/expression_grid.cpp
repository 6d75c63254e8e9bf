#include "blendmetric/experiment/expression_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/vertex_distance.h"

namespace blendmetric {
namespace {

int steps_of(double step) {
  if (!(step > 0) || step > 1) throw InputError("--step: must be in (0, 1]");
  const double inv = 1.0 / step;
  const int m = static_cast<int>(std::lround(inv));
  if (std::abs(inv - m) > 1e-6) throw InputError("--step: 1 must be a whole multiple of the step");
  return m;
}

double binomial(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

}  // namespace

double grid_size(int num_targets, double step, WeightConstraint constraint) {
  const int m = steps_of(step);
  // Simplex: integer vectors with sum <= m, C(m + n, n); box: (m + 1)^n.
  if (constraint == WeightConstraint::kSimplex) return binomial(m + num_targets, num_targets);
  return std::pow(m + 1.0, num_targets);
}

ExpressionSet expression_grid(const Rig& rig, double step, double max_size) {
  const int m = steps_of(step);
  const int n = rig.num_targets();
  const double size = grid_size(n, step, rig.constraint);
  if (size > max_size) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "--step: the grid would have %.3g vectors (limit %.3g); use a coarser step", size,
                  max_size);
    throw InputError(buf);
  }
  const bool simplex = rig.constraint == WeightConstraint::kSimplex;
  ExpressionSet set;
  set.weights.resize(static_cast<Eigen::Index>(size), n);
  std::vector<int> c(static_cast<size_t>(n), 0);
  Eigen::Index row = 0;
  // Odometer over integer vectors, skipping those whose sum exceeds m under the simplex.
  while (true) {
    for (int k = 0; k < n; ++k) set.weights(row, k) = c[k] / static_cast<double>(m);
    ++row;
    int k = n - 1;
    while (k >= 0) {
      ++c[k];
      const int sum = std::accumulate(c.begin(), c.end(), 0);
      if (c[k] <= m && (!simplex || sum <= m)) break;
      c[k] = 0;
      --k;
    }
    if (k < 0) break;
  }
  set.weights.conservativeResize(row, n);
  const int digits = static_cast<int>(std::to_string(row).size());
  for (Eigen::Index i = 0; i < row; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "g%0*ld", digits, static_cast<long>(i + 1));
    set.ids.emplace_back(buf);
  }
  return set;
}

ExpressionSet select_uniform_by_distance(const Rig& rig, const ExpressionSet& candidates, int count,
                                         std::vector<double>* distances) {
  const VertexDistance dist(rig);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(rig.num_targets());
  std::vector<std::pair<double, int>> order;
  for (int i = 0; i < candidates.size(); ++i) {
    const double d = dist(candidates.weights.row(i).transpose(), zero);
    if (d > 0) order.emplace_back(d, i);
  }
  if (count < 2 || static_cast<int>(order.size()) < count) {
    throw InputError("--count: need at least 2 and at most " + std::to_string(order.size()) +
                     " (the non-neutral candidates)");
  }
  std::sort(order.begin(), order.end());
  const double lo = order.front().first, hi = order.back().first;
  std::vector<bool> used(order.size(), false);
  std::vector<size_t> picked;
  for (int j = 0; j < count; ++j) {
    const double target = lo + (hi - lo) * j / (count - 1);
    const auto it = std::lower_bound(order.begin(), order.end(), std::make_pair(target, -1));
    const size_t pos = static_cast<size_t>(it - order.begin());
    size_t best = order.size();
    double best_gap = 0;
    // The nearest unused candidate below and above the target; ties go below.
    size_t below = pos, above = pos;
    while (below > 0 && used[below - 1]) --below;
    while (above < order.size() && used[above]) ++above;
    if (below > 0) {
      best = below - 1;
      best_gap = target - order[below - 1].first;
    }
    if (above < order.size() && (best == order.size() || order[above].first - target < best_gap)) {
      best = above;
    }
    used[best] = true;
    picked.push_back(best);
  }
  std::sort(picked.begin(), picked.end());
  std::vector<int> rows;
  for (const size_t j : picked) {
    rows.push_back(order[j].second);
    if (distances) distances->push_back(order[j].first);
  }
  // With the candidates' other columns (a parametric description such as emo_*), which
  // later steps read.
  return candidates.subset(rows);
}

}  // namespace blendmetric
