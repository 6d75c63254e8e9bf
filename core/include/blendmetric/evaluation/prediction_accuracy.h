// Prediction accuracy of a distance as a decision-maker on labelled triplets (paper
// 4.2), and the seeded splits of the evaluation protocol (4.1).
#pragma once

#include <vector>

#include "blendmetric/judgments/labels.h"

namespace blendmetric {

// Mean triplet_credit of D over `labels` (indices `subset`, all if empty): the share for
// which D[ref][a] < D[ref][c] agrees with r = 1 (and > with r = 0), a tie counting half.
double prediction_accuracy(const Eigen::MatrixXd& D, const std::vector<LabeledTriplet>& labels,
                           const std::vector<int>& subset = {});

struct Split {
  std::vector<int> train, test;
};
// A seeded random split of n items with round(train_share * n) in train.
Split random_split(int n, double train_share, unsigned long seed);
// k folds over `items` (shuffled with `seed`): fold f tests items f, f+k, ... of the
// shuffled order and trains on the rest.
std::vector<Split> k_folds(const std::vector<int>& items, int k, unsigned long seed);

// Mean and half-width of a 95% interval (Student t) of `values`.
struct Interval {
  double mean = 0, half_width = 0;
  int n = 0;
};
Interval mean_interval95(const std::vector<double>& values);

}  // namespace blendmetric
