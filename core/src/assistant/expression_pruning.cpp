#include "blendmetric/assistant/expression_pruning.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

void check_matrix(const Eigen::MatrixXd& d) {
  if (d.rows() != d.cols()) throw InputError("distance matrix: not square");
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    for (Eigen::Index j = 0; j < d.cols(); ++j) {
      if (!(d(i, j) >= 0) || !std::isfinite(d(i, j))) {
        throw InputError("distance matrix: entry (" + std::to_string(i) + ", " + std::to_string(j) +
                         ") is negative or not finite");
      }
    }
  }
}

// Each expression's nearest kept one (ties: the lower index), and the covering radius.
PruneSummary assign(const Eigen::MatrixXd& d, std::vector<int> kept) {
  std::sort(kept.begin(), kept.end());
  PruneSummary s;
  const Eigen::Index m = d.rows();
  s.representative.assign(static_cast<size_t>(m), -1);
  s.distance.assign(static_cast<size_t>(m), std::numeric_limits<double>::infinity());
  for (Eigen::Index j = 0; j < m; ++j) {
    for (const int k : kept) {
      const double dist = k == j ? 0.0 : d(k, j);
      if (dist < s.distance[static_cast<size_t>(j)]) {
        s.distance[static_cast<size_t>(j)] = dist;
        s.representative[static_cast<size_t>(j)] = k;
      }
    }
    s.covering_radius = std::max(s.covering_radius, s.distance[static_cast<size_t>(j)]);
  }
  s.kept = std::move(kept);
  return s;
}

}  // namespace

PruneSummary prune_by_threshold(const Eigen::MatrixXd& d, double threshold) {
  check_matrix(d);
  if (!(threshold >= 0) || !std::isfinite(threshold))
    throw InputError("threshold: must be a finite number >= 0");
  const Eigen::Index m = d.rows();
  auto covers = [&](Eigen::Index i, Eigen::Index j) { return i == j || d(i, j) <= threshold; };
  // gain[i]: how many not yet covered expressions i would cover.
  std::vector<int> gain(static_cast<size_t>(m), 0);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) gain[static_cast<size_t>(i)] += covers(i, j);
  }
  std::vector<char> covered(static_cast<size_t>(m), 0);
  std::vector<int> kept;
  Eigen::Index left = m;
  while (left > 0) {
    const auto best =
        std::max_element(gain.begin(), gain.end()) - gain.begin();  // first of the largest
    kept.push_back(static_cast<int>(best));
    for (Eigen::Index j = 0; j < m; ++j) {
      if (covered[static_cast<size_t>(j)] || !covers(best, j)) continue;
      covered[static_cast<size_t>(j)] = 1;
      --left;
      // j no longer counts for anyone who covers it.
      for (Eigen::Index i = 0; i < m; ++i) gain[static_cast<size_t>(i)] -= covers(i, j);
    }
  }
  return assign(d, kept);
}

PruneSummary prune_to_budget(const Eigen::MatrixXd& d, int keep) {
  check_matrix(d);
  const Eigen::Index m = d.rows();
  if (keep < 1 || keep > m) {
    throw InputError("keep: must be between 1 and the number of expressions (" + std::to_string(m) +
                     ")");
  }
  Eigen::Index first = 0;
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double r = d.row(i).maxCoeff();
    if (r < best) {
      best = r;
      first = i;
    }
  }
  std::vector<int> kept{static_cast<int>(first)};
  std::vector<double> nearest(static_cast<size_t>(m));
  std::vector<char> is_kept(static_cast<size_t>(m), 0);
  is_kept[static_cast<size_t>(first)] = 1;
  for (Eigen::Index j = 0; j < m; ++j)
    nearest[static_cast<size_t>(j)] = j == first ? 0.0 : d(first, j);
  while (static_cast<int>(kept.size()) < keep) {
    // The farthest expression not kept yet (a kept one is at 0, but so may be a copy).
    Eigen::Index far = -1;
    for (Eigen::Index j = 0; j < m; ++j) {
      if (is_kept[static_cast<size_t>(j)]) continue;
      if (far < 0 || nearest[static_cast<size_t>(j)] > nearest[static_cast<size_t>(far)]) far = j;
    }
    kept.push_back(static_cast<int>(far));
    is_kept[static_cast<size_t>(far)] = 1;
    for (Eigen::Index j = 0; j < m; ++j) {
      nearest[static_cast<size_t>(j)] =
          std::min(nearest[static_cast<size_t>(j)], j == far ? 0.0 : d(far, j));
    }
  }
  return assign(d, kept);
}

}  // namespace blendmetric
