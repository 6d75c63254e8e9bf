// The stages of `run_experiment` (experiment_pipeline.h), each a function from the
// options and the earlier stages' results to a typed result; the report
// (report/experiment_report.h) is written from these results alone.
//
//   experiment_expressions  the grid and uniform-by-distance selection (3.3), or a given set
//   experiment_judgments    triplets (3.4) and SIMULATED responses, or given responses
//   aggregate_responses     quality control and labels (4.1; experiment/aggregation.h)
//   study_data              the features (3.5; evaluation/study_data.h)
//   experiment_evaluation   Table 1 over splits of the triplets and of the expressions
//   experiment_learning     the metric learned on all labels, with its provenance
//   compare_distances       the three distance matrices and Table 2
//   experiment_clustering   MDS + k-means against experimental clusters (4.4.2, Eq. 7)
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "blendmetric/evaluation/experiment_pipeline.h"
#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/experiment/responses.h"
#include "blendmetric/experiment/triplets.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/metric/metric_learning.h"
#include "blendmetric/rig/expression_set.h"
#include "blendmetric/rig/rig.h"
#include "blendmetric/run/run_control.h"

namespace blendmetric {

struct ExperimentExpressions {
  ExpressionSet expressions;  // M expressions
  long grid_size = 0;         // the grid they were selected from; 0 when given
  Eigen::MatrixXd params;     // M x P parametric description (the weights, or --parametric-columns)
  std::vector<std::string> param_names;
};
// The expressions of options.expressions_file, or selected from the weight grid. Throws
// InputError for given responses without given expressions, or parametric columns that
// match nothing.
ExperimentExpressions experiment_expressions(const Rig& rig, const ExperimentOptions& options);

struct ExperimentJudgments {
  bool given = false;             // responses read from options.responses_file
  std::vector<Triplet> triplets;  // rows index the expressions
  std::vector<std::string> triplet_ids;
  std::vector<Response> responses;
  std::vector<QualificationItem>
      qualification;      // the simulated study's answer key; empty when given
  std::string observers;  // provenance text
};
// Given responses (their triplets resolved against `expressions`, InputError for an id
// not among them) or a simulated triplet study on all triplets without imperceptible
// pairs, seeded with options.seed.
ExperimentJudgments experiment_judgments(const Rig& rig, const ExperimentOptions& options,
                                         const ExpressionSet& expressions);

struct ExperimentEvaluation {
  EvaluationOptions triplet_options, expression_options;
  EvaluationResult triplet_splits;     // Table 1, the paper's 70/30 splits of the triplets
  EvaluationResult expression_splits;  // Table 1 over splits of the expressions
};
// Both Table 1 protocols on `data` (labels set), seeded with options.seed; progress as
// run_experiment reports it (0.2 to 0.9). Throws Cancelled when control.cancel is set.
ExperimentEvaluation experiment_evaluation(const StudyData& data, const ExperimentOptions& options,
                                           const RunControl& control);

struct ExperimentLearning {
  Eigen::MatrixXd normalized;  // M x F, the features as the metric sees them
  LearnedMetric metric;        // with provenance and accuracy entries
  MetricLearningSummary solver;
};
// The metric learned on all labels of `data` with the cross-validated lambda, its
// provenance (observers, face, protocol, date, rig fingerprint) and accuracies.
ExperimentLearning experiment_learning(const Rig& rig, const ExperimentOptions& options,
                                       const StudyData& data, const ExperimentJudgments& judgments,
                                       const ExperimentEvaluation& evaluation);

struct DistanceCorrelation {
  std::string pair;  // "Euclidean vs parametric", ...
  double pearson = 0, spearman = 0;
};
struct ExperimentComparison {
  Eigen::MatrixXd euclidean, parametric, perceptual;  // M x M
  std::vector<DistanceCorrelation> table2;            // over the upper triangles
};
// The three distance matrices of the study and their correlations (Table 2).
ExperimentComparison compare_distances(const StudyData& data, const ExperimentLearning& learning,
                                       const Eigen::MatrixXd& params);

struct ClusteredMetric {
  std::string name, file;     // "Euclidean", "euclidean"
  Eigen::MatrixXd embedding;  // M x 2 classical MDS
  std::vector<int> mapped;    // k-means clusters matched to the experimental categories
  std::vector<bool> flagged;  // mapped differs from the experiment
  double accuracy = 0;        // Eq. 7, percent
};
struct ExperimentClustering {
  std::vector<std::string> names;  // the categories
  std::vector<int> experimental;   // per expression; empty: no clustering evaluation
  std::string source;              // where the experimental clusters came from
  std::vector<ClusteredMetric> metrics;
};
// Experimental clusters from options.clusters_file, or a SIMULATED categorisation when
// the rig has happy, angry, surprised and sad targets and the judgments were simulated;
// then each metric's MDS + k-means clustering and its accuracy.
ExperimentClustering experiment_clustering(const Rig& rig, const ExperimentOptions& options,
                                           const ExpressionSet& expressions,
                                           const ExperimentJudgments& judgments,
                                           const ExperimentComparison& comparison);

// Everything the report is written from.
struct ExperimentResults {
  ExperimentExpressions expressions;
  std::vector<std::string> faces;  // thumbnail per expression, relative to the report; may be empty
  ExperimentJudgments judgments;
  AggregationResult labels;
  StudyData data;
  ExperimentEvaluation evaluation;
  ExperimentLearning learning;
  ExperimentComparison comparison;
  ExperimentClustering clustering;
  double seconds = 0;  // wall time up to the report
};

}  // namespace blendmetric
