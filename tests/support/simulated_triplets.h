// Triplet labels simulated from a known diagonal metric, for the learning tests and
// benchmark. Written from Eqs. 5 and 6 directly, independently of the library's
// objective.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "blendmetric/judgments/labels.h"

namespace blendmetric::testing {

// Uniform [0, 1) from the top 53 bits of a mt19937_64 draw (portable across standard
// libraries, unlike std::uniform_real_distribution).
double uniform01(std::mt19937_64& rng);

struct SimulatedTriplets {
  Eigen::MatrixXd features;      // items x F, uniform [0, 1)
  Eigen::VectorXd true_weights;  // F, `nonzero` entries > 0, the rest exactly 0
  std::vector<LabeledTriplet> labels;
};

// `items` random feature vectors; true weights: `nonzero` randomly placed entries drawn
// uniformly from [min_weight, max_weight), the others 0. Triplets: every (ref, {a, c})
// with three different items, the order of a and c randomised, then `triplets` of them
// drawn without replacement (all when triplets <= 0 or more than exist). Each label r
// is drawn from Eq. 5 with the exact distances of Eq. 6 under the true weights, so the
// labels are as noisy as the logistic model says.
SimulatedTriplets simulate_triplets(int items, int features, int nonzero, int triplets,
                                    std::uint64_t seed, double min_weight = 2.0,
                                    double max_weight = 20.0);

// Eq. 6 with the exact square root.
double weighted_distance(const Eigen::VectorXd& w, const Eigen::MatrixXd& f, int i, int j);

}  // namespace blendmetric::testing
