#include "blendmetric/evaluation/prediction_accuracy.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "blendmetric/judgments/triplet_credit.h"

namespace blendmetric {

double prediction_accuracy(const Eigen::MatrixXd& D, const std::vector<LabeledTriplet>& labels,
                           const std::vector<int>& subset) {
  double correct = 0;
  size_t n = 0;
  auto score = [&](const LabeledTriplet& l) {
    correct += triplet_credit(l, D(l.ref, l.a), D(l.ref, l.c));
    ++n;
  };
  if (subset.empty()) {
    for (const auto& l : labels) score(l);
  } else {
    for (int i : subset) score(labels[static_cast<size_t>(i)]);
  }
  return n ? correct / static_cast<double>(n) : 0.0;
}

Split random_split(int n, double train_share, unsigned long seed) {
  std::vector<int> idx(static_cast<size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  const auto cut = static_cast<std::ptrdiff_t>(std::lround(train_share * n));
  Split s;
  s.train.assign(idx.begin(), idx.begin() + cut);
  s.test.assign(idx.begin() + cut, idx.end());
  std::sort(s.train.begin(), s.train.end());
  std::sort(s.test.begin(), s.test.end());
  return s;
}

std::vector<Split> k_folds(const std::vector<int>& items, int k, unsigned long seed) {
  std::vector<int> idx = items;
  std::mt19937_64 rng(seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  std::vector<Split> folds(static_cast<size_t>(k));
  for (size_t i = 0; i < idx.size(); ++i) {
    for (int f = 0; f < k; ++f) {
      (static_cast<int>(i % static_cast<size_t>(k)) == f ? folds[f].test : folds[f].train)
          .push_back(idx[i]);
    }
  }
  return folds;
}

Interval mean_interval95(const std::vector<double>& v) {
  Interval r;
  r.n = static_cast<int>(v.size());
  if (v.empty()) return r;
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  if (v.size() < 2) return r;
  double ss = 0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  // Two-sided 97.5% quantiles of Student's t for 1..30 degrees of freedom; 1.96 beyond.
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  const size_t df = v.size() - 1;
  r.half_width = (df <= 30 ? t[df - 1] : 1.96) * sd / std::sqrt(static_cast<double>(v.size()));
  return r;
}

}  // namespace blendmetric
