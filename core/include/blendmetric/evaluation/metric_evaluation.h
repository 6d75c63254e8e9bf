// The paper's evaluation protocol (4.1-4.2) for the six metrics of Table 1 —
// Euclidean, parametric, dominant target, uniform weight, perceptual and perceptual +
// parametric — repeated over seeded 70/30 splits so differences can be told from noise,
// with 5-fold cross-validation on each training part to choose lambda.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "blendmetric/evaluation/prediction_accuracy.h"
#include "blendmetric/metric/metric_learning.h"

namespace blendmetric {

// Everything the evaluation needs about one study.
struct StudyData {
  std::vector<std::string> ids;         // expression ids (M)
  Eigen::MatrixXd euclidean;            // M x M mean vertex distances
  Eigen::MatrixXd features;             // M x F raw features (normalised inside)
  std::vector<std::string> feature_names;
  Eigen::MatrixXd params;               // M x P parametric description (blend weights)
  std::vector<std::string> param_names;
  std::vector<LabeledTriplet> labels;
};

struct EvaluationOptions {
  double train_share = 0.7;
  int folds = 5;
  std::vector<double> lambdas = {0.1};  // grid searched by cross-validation
  int repeats = 10;                     // seeded splits seed, seed+1, ...
  unsigned long seed = 1;
  MetricLearningOptions learning;
};

struct MetricScore {
  std::string name;
  std::vector<double> test_accuracy;  // one per repeat
  Interval test;                      // mean and 95% interval over repeats
  Interval cv;                        // cross-validated accuracy on the training parts
};

struct EvaluationResult {
  std::vector<MetricScore> table1;  // the six metrics, in the paper's order
  // Mean cross-validated accuracy of the perceptual metric per lambda of the grid.
  std::vector<std::pair<double, Interval>> lambda_cv;
  double chosen_lambda = 0.1;       // the lambda with the best mean CV accuracy
  int repeats = 0;
  int train_tuples = 0, test_tuples = 0;
};

// Min-max normalised features (over the M rows) with the parameters appended, for the
// perceptual + parametric metric.
Eigen::MatrixXd normalized_features(const Eigen::MatrixXd& raw);

// Mean k-fold cross-validated accuracy of the perceptual metric over all `labels`
// (folds seeded by `seed`), each fold learned with `learning`; `euclidean` (optional)
// receives the accuracy of matrix `baseline` on the same test folds.
double cross_validated_accuracy(const Eigen::MatrixXd& normalized_features, const std::vector<LabeledTriplet>& labels,
                                int folds, unsigned long seed, const MetricLearningOptions& learning,
                                const Eigen::MatrixXd* baseline = nullptr, double* baseline_accuracy = nullptr);

// Runs the protocol; `progress(done, total)` is called after each unit of work.
EvaluationResult evaluate_metrics(const StudyData& data, const EvaluationOptions& options,
                                  const std::function<void(int, int)>& progress = {});

}  // namespace blendmetric
