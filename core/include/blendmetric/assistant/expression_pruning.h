// Perceptual pruning of an expression set (paper 5.1: "if the perceived distance is too
// small between some blendshape models ... there is no need to generate and store all
// of them"): keep a small subset so that every removed expression has a kept one close
// to it under a distance (the learned metric's matrix, usually).
//
//   prune_by_threshold  greedy set cover: expression i covers every j with d(i, j) <= T;
//                       repeatedly keep the expression covering the most not yet covered
//                       ones (ties: lowest index) until all are covered. Every removed
//                       expression is within T of a kept one; the kept set is within a
//                       factor H(max cover size) <= 1 + ln M of the smallest such set.
//                       T = 0 keeps exactly one of each group of expressions at distance
//                       0 (perceptually identical under the metric).
//   prune_to_budget     k-centre by farthest-point traversal (Gonzalez 1985): the first
//                       kept expression is the 1-centre (smallest largest distance), then
//                       repeatedly the one farthest from all kept; its covering radius is
//                       within a factor 2 of the best possible for K.
// Cost: O(M^2) time over the M x M matrix, O(M) extra memory.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace blendmetric {

struct PruneSummary {
  std::vector<int> kept;            // indices of kept expressions, ascending
  std::vector<int> representative;  // per expression: the nearest kept one (itself if kept)
  std::vector<double> distance;     // per expression: distance to its representative
  double covering_radius = 0;       // largest distance of any expression to its representative
};

// `d`: M x M symmetric, finite, >= 0 distances. Throws InputError on a matrix that is
// not square, or has a negative or non-finite entry, on T < 0, or K outside [1, M].
PruneSummary prune_by_threshold(const Eigen::MatrixXd& d, double threshold);
PruneSummary prune_to_budget(const Eigen::MatrixXd& d, int keep);

}  // namespace blendmetric
