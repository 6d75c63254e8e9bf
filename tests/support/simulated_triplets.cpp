#include "support/simulated_triplets.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace blendmetric::testing {

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double weighted_distance(const Eigen::VectorXd& w, const Eigen::MatrixXd& f, int i, int j) {
  double q = 0;
  for (Eigen::Index k = 0; k < f.cols(); ++k) {
    const double d = f(i, k) - f(j, k);
    q += w[k] * d * d;
  }
  return std::sqrt(q);
}

SimulatedTriplets simulate_triplets(int items, int features, int nonzero, int triplets,
                                    std::uint64_t seed, double min_weight, double max_weight) {
  std::mt19937_64 rng(seed);
  SimulatedTriplets s;
  s.features.resize(items, features);
  for (int i = 0; i < items; ++i) {
    for (int k = 0; k < features; ++k) s.features(i, k) = uniform01(rng);
  }
  // Random support: a Fisher-Yates shuffle of the feature indices with our own draws.
  std::vector<int> order(static_cast<size_t>(features));
  std::iota(order.begin(), order.end(), 0);
  for (int k = features - 1; k > 0; --k)
    std::swap(order[k], order[rng() % static_cast<std::uint64_t>(k + 1)]);
  s.true_weights = Eigen::VectorXd::Zero(features);
  for (int k = 0; k < nonzero && k < features; ++k) {
    s.true_weights[order[k]] = min_weight + (max_weight - min_weight) * uniform01(rng);
  }

  std::vector<LabeledTriplet> all;
  for (int ref = 0; ref < items; ++ref) {
    for (int a = 0; a < items; ++a) {
      for (int c = a + 1; c < items; ++c) {
        if (a == ref || c == ref) continue;
        LabeledTriplet t{ref, a, c, 0, 0, 0};
        if (rng() & 1) std::swap(t.a, t.c);
        all.push_back(t);
      }
    }
  }
  const size_t n = triplets <= 0 ? all.size() : std::min(all.size(), static_cast<size_t>(triplets));
  for (size_t k = 0; k < n; ++k) {  // partial Fisher-Yates: the first n are a random subset
    std::swap(all[k], all[k + rng() % static_cast<std::uint64_t>(all.size() - k)]);
  }
  all.resize(n);
  for (auto& t : all) {
    const double da = weighted_distance(s.true_weights, s.features, t.ref, t.a);
    const double dc = weighted_distance(s.true_weights, s.features, t.ref, t.c);
    const double p_a = 1.0 / (1.0 + std::exp(da - dc));  // Eq. 5: A judged closer
    t.r = uniform01(rng) < p_a ? 1 : 0;
  }
  s.labels = std::move(all);
  return s;
}

}  // namespace blendmetric::testing
