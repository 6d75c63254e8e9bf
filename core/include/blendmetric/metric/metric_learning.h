// Learning the diagonal perceptual metric from labelled triplets (paper 3.6 and 4.1).
//
// For a triplet <A, B, C> with reference B and label r (1: observers found A closer),
//   D(X, Y) = sqrt((f_X - f_Y)^T W (f_X - f_Y)),   W = diag(w), w >= 0      (Eq. 6)
//   P       = 1 / (1 + exp(D(B, A) - D(B, C)))     for r = 1; 1 - P for r = 0 (Eq. 5)
//   L(w)    = -sum_t log P_t + lambda ||w||_1                                 (Eq. 4)
// Because w >= 0, ||w||_1 = sum_j w_j is linear and L is smooth on the feasible set.
//
// Distance guard: learning uses D = sqrt(q + kDistanceEpsilon), q the weighted squared
// difference, which is smooth for w >= 0 (the exact square root is not where q = 0) and
// changes no distance by more than sqrt(kDistanceEpsilon) = 1e-6; a pair with identical
// features contributes a constant. Its consequence for all-zero weights:
// docs/derivations.md, "Metric learning: the distance guard".
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/judgments/labels.h"
#include "blendmetric/metric/learned_metric.h"

namespace blendmetric {

inline constexpr double kDistanceEpsilon = 1e-12;

struct MetricLearningOptions {
  double lambda = 0.1;  // L1 weight of Eq. 4 (the paper's value)
  unsigned seed = 1;    // the random initial weights
  // Initial weights are drawn uniformly from [0, init_scale) (the paper: "initialized
  // with random values").
  double init_scale = 1.0;
  int max_iterations = 500;
  // Ceres stopping rules (ceres::GradientProblemSolver::Options, in terms of u with
  // w = u^2): relative decrease of L per step, max-norm of dL/du, relative step size.
  // 1e-14 on L reaches a KKT residual near 1e-6 of the starting gradient; the iteration
  // limit is rarely reached (about 100 iterations at the paper's size).
  double function_tolerance = 1e-14;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-14;
  // Optional: the learning group of each feature (0 .. G-1; empty: each feature its own).
  // Features of one group share one weight, and the L1 term counts each group once, so
  // a region's modes stay one region-restricted Euclidean term (see learning_groups).
  std::vector<int> groups;
  // Optional: a fixed weight per feature (empty: none) added to the learned weights
  // after the solve, a term under the learned metric that the labels cannot prune or
  // rescale. (Inside the solve, as a lower bound w >= floor, it does not hold: the
  // logistic loss of Eq. 5 rewards larger distances, so the other weights grow until the
  // floor hardly counts; docs/derivations.md.) The reported objective is Eq. 4 at the
  // learned weights, before the floor. use_region_learning sets it.
  std::vector<double> floor;
};

// Region-aware learning on features named `feature_names`: groups from learning_groups,
// and the floor `euclidean_floor` on the whole-face modes (region.face.shape.*, whose
// squared differences sum to the mean squared vertex distance over the feature region in
// span units), 0 elsewhere: a Euclidean term under the learned ones, so a rig the labels
// never saw is still ordered by its geometry where the learned terms do not tell faces
// apart.
void use_region_learning(MetricLearningOptions& o, const std::vector<std::string>& feature_names,
                         double euclidean_floor = 0);

// Groups for learning_groups: a region feature's group is region_feature_group(name)
// (a region's modes together, a region's left and right halves together); every other
// feature is its own group. Returns one index per name, numbered in order of first use.
std::vector<int> learning_groups(const std::vector<std::string>& feature_names);

// The solver's report: objective (L(w) of Eq. 4 at the solution, with the distance
// guard), iterations (L-BFGS iterations), seconds (wall time of learn_metric, set-up
// included), nonzero, tuples (training triplets), converged (a Ceres tolerance was met,
// not the iteration limit or a line-search failure), why it stopped, and the KKT
// residual at the result (see kkt_residual).
struct MetricLearningSummary : MetricTraining {
  std::string message;
  double kkt_residual = 0;
};

// A weight counts as non-zero above kNonzeroWeightThreshold * max(1, largest weight).
// Features are normalised to [0, 1], so w_j bounds feature j's share of q; 1e-8 is far
// below anything that changes a distance. The solver sets weights it prunes to exactly 0,
// so the threshold only ignores round-off.
inline constexpr double kNonzeroWeightThreshold = 1e-8;
double nonzero_threshold(const Eigen::VectorXd& weights);
int count_nonzero_weights(const Eigen::VectorXd& weights);

// Largest violation of the KKT conditions of Eq. 4 with w >= 0 given the gradient of L:
// |dL/dw_j| where w_j > 0, max(0, -dL/dw_j) where w_j = 0. Zero at an exact optimum.
double kkt_residual(const Eigen::VectorXd& weights, const Eigen::VectorXd& gradient);

// L(w) of Eq. 4 and its gradient for a fixed training set, with the per-pair squared
// feature differences precomputed once: a triplet's distances come from the pairs
// (ref, a) and (ref, c), so the distinct pairs (at most M(M-1)/2 for M expressions,
// 378 for the paper's 28) are stored as a P x F matrix and one evaluation is two
// matrix-vector products with it plus O(T) scalar work.
class MetricObjective {
 public:
  // features: M x F, one normalised feature vector per row; labels index its rows.
  // Throws InputError if the labels or features are unusable (an index out of range, a
  // repeated row in a triplet, r not 0/1, non-finite features, no labels or features).
  // groups (optional): as MetricLearningOptions::groups; the weights are then one per
  // group, and a pair's difference for a group is the sum over its features.
  MetricObjective(const Eigen::MatrixXd& features, const std::vector<LabeledTriplet>& labels,
                  double lambda, const std::vector<int>& groups = {});

  int num_weights() const { return static_cast<int>(pair_diffs_.cols()); }
  int num_triplets() const { return static_cast<int>(pair_a_.size()); }
  int num_pairs() const { return static_cast<int>(pair_diffs_.rows()); }
  double lambda() const { return lambda_; }

  // L(w); with `gradient`, also dL/dw (resized to F). w must have F entries, all >= 0
  // (std::invalid_argument otherwise).
  double evaluate(const Eigen::VectorXd& w, Eigen::VectorXd* gradient = nullptr) const;

 private:
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> pair_diffs_;  // P x F
  std::vector<int> pair_a_, pair_c_;  // per triplet: rows of pair_diffs_ for (ref,a), (ref,c)
  std::vector<double> sign_;          // +1 when r = 1, -1 when r = 0
  double lambda_;
};

// Minimises Eq. 4 over w >= 0 from random initial weights (options.seed) with Ceres'
// L-BFGS on w = u^2 (see the .cpp for why not a bounded trust region). `features`
// are already normalised (apply_ranges). The result has `weights`, `lambda` and
// `training` and `software` set; feature_names, ranges, observers and rig_fingerprint are
// the caller's to fill.
// `summary` (optional) receives the solver report. Deterministic for a fixed seed and
// input (single-threaded). Throws InputError as MetricObjective does.
LearnedMetric learn_metric(const Eigen::MatrixXd& features,
                           const std::vector<LabeledTriplet>& labels,
                           const MetricLearningOptions& options = {},
                           MetricLearningSummary* summary = nullptr);

// Fraction of `labels` whose r the weighted distance predicts: the mean triplet_credit
// (1 when the nearer candidate is the majority's, 1/2 on a tie, where the model's P is
// exactly 1/2), so all-zero weights score 0.5. Uses the exact distances (no guard);
// `features` are normalised, M x F; labels must index its rows. Returns 0 for no labels.
double prediction_accuracy(const Eigen::VectorXd& weights, const Eigen::MatrixXd& features,
                           const std::vector<LabeledTriplet>& labels);

}  // namespace blendmetric
