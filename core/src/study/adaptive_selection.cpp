#include "blendmetric/study/adaptive_selection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace blendmetric {

std::vector<LabeledTriplet> majority_labels(const std::vector<Triplet>& triplets,
                                            const std::vector<int>& votes_a,
                                            const std::vector<int>& votes_c) {
  std::vector<LabeledTriplet> out;
  for (size_t t = 0; t < triplets.size(); ++t) {
    if (votes_a[t] == votes_c[t]) continue;
    out.push_back({triplets[t].ref, triplets[t].a, triplets[t].c, votes_a[t] > votes_c[t] ? 1 : 0,
                   votes_a[t], votes_c[t]});
  }
  return out;
}

std::vector<double> triplet_uncertainty(const Eigen::VectorXd& w, const Eigen::MatrixXd& f,
                                        const std::vector<Triplet>& triplets) {
  auto d = [&](int x, int y) {
    return std::sqrt((f.row(x) - f.row(y)).array().square().matrix().dot(w));
  };
  std::vector<double> u(triplets.size());
  for (size_t t = 0; t < triplets.size(); ++t) {
    const Triplet& tr = triplets[t];
    const double p = 1.0 / (1.0 + std::exp(d(tr.ref, tr.a) - d(tr.ref, tr.c)));
    u[t] = 1.0 - std::abs(2.0 * p - 1.0);
  }
  return u;
}

std::vector<double> current_uncertainty(const Eigen::MatrixXd& f,
                                        const std::vector<Triplet>& triplets,
                                        const std::vector<int>& votes_a,
                                        const std::vector<int>& votes_c,
                                        const MetricLearningOptions& options, int min_labels) {
  const std::vector<LabeledTriplet> labels = majority_labels(triplets, votes_a, votes_c);
  if (static_cast<int>(labels.size()) < min_labels)
    return std::vector<double>(triplets.size(), 1.0);
  const LearnedMetric m = learn_metric(f, labels, options);
  return triplet_uncertainty(m.weights, f, triplets);
}

std::vector<int> pick_triplets(const std::vector<double>& priority, const std::vector<int>& votes,
                               const std::vector<char>& seen, int floor_votes,
                               const TripletPick& pick) {
  const size_t n = votes.size();
  std::vector<int> candidates;
  bool below_floor = false;
  for (size_t t = 0; t < n; ++t) {
    if ((!seen.empty() && seen[t]) || votes[t] >= pick.max_votes) continue;
    candidates.push_back(static_cast<int>(t));
    below_floor = below_floor || votes[t] < floor_votes;
  }
  auto by_priority = [&](int x, int y) {
    if (priority[x] != priority[y]) return priority[x] > priority[y];
    if (votes[x] != votes[y]) return votes[x] < votes[y];
    return x < y;
  };
  auto by_votes = [&](int x, int y) {
    if (votes[x] != votes[y]) return votes[x] < votes[y];
    if (priority[x] != priority[y]) return priority[x] > priority[y];
    return x < y;
  };
  const size_t k = std::min(candidates.size(), static_cast<size_t>(std::max(pick.count, 0)));
  if (below_floor) {
    std::partial_sort(candidates.begin(), candidates.begin() + k, candidates.end(), by_votes);
  } else {
    std::partial_sort(candidates.begin(), candidates.begin() + k, candidates.end(), by_priority);
  }
  candidates.resize(k);
  return candidates;
}

}  // namespace blendmetric
