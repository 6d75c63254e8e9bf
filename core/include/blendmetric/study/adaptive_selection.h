// Adaptive vote allocation (beyond the paper): re-fit the metric on the labels so far
// and give the next votes to the triplets the current metric is least sure about.
//
// Uncertainty of a triplet under a learned diagonal metric w (Eq. 5):
//   P = 1 / (1 + exp(D(B, A) - D(B, C))),   u = 1 - |2P - 1|   (1: a coin flip, 0: sure)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "blendmetric/experiment/triplets.h"
#include "blendmetric/judgments/labels.h"
#include "blendmetric/metric/metric_learning.h"

namespace blendmetric {

// Majority labels from canonical vote counts (ties and unvoted triplets left out).
std::vector<LabeledTriplet> majority_labels(const std::vector<Triplet>& triplets,
                                            const std::vector<int>& votes_a,
                                            const std::vector<int>& votes_c);

// u per triplet under weights `w` over `normalized_features` (M x F rows).
std::vector<double> triplet_uncertainty(const Eigen::VectorXd& w,
                                        const Eigen::MatrixXd& normalized_features,
                                        const std::vector<Triplet>& triplets);

// Learns the metric on the majority labels of the votes so far (learn_metric with
// `options`) and returns u per triplet; all 1 (nothing known) when fewer than
// `min_labels` triplets have a label.
std::vector<double> current_uncertainty(const Eigen::MatrixXd& normalized_features,
                                        const std::vector<Triplet>& triplets,
                                        const std::vector<int>& votes_a,
                                        const std::vector<int>& votes_c,
                                        const MetricLearningOptions& options, int min_labels = 20);

struct TripletPick {
  int count = 10;      // originals per HIT
  int max_votes = 20;  // no triplet gets more votes (votes include HITs in progress)
};

// The `count` triplets for one worker's next HIT, never one the worker has seen
// (`seen`, per triplet, may be empty) nor one at max_votes: fewest votes first while
// any triplet is below `floor_votes` (the balanced base phase), then by `priority`
// (higher first: the uncertainty for adaptive, a random draw for random), ties by
// fewer votes, then index. Returns fewer than `count` when too few are available.
std::vector<int> pick_triplets(const std::vector<double>& priority, const std::vector<int>& votes,
                               const std::vector<char>& seen, int floor_votes,
                               const TripletPick& pick);

}  // namespace blendmetric
