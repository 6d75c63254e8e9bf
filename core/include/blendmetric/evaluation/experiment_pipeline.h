// `blendmetric experiment`: the paper's whole study from the expression grid to the
// report, on simulated observers or on given expressions and judgments.
//
// Steps: grid (3.3) -> uniform-by-distance selection -> triplets without imperceptible
// pairs (3.4) -> responses (SIMULATED observers, or a given responses.csv) -> quality
// control and labels (4.1) -> the features (3.5; region features optionally) -> Table 1
// over repeated seeded splits of the triplets and of the expressions, with cross-
// validated lambda (4.1-4.2) -> the metric learned on all labels ->
// Table 2 correlations -> MDS + k-means clustering accuracy (4.4.2, Eq. 7) -> report.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/experiment/simulated_observers.h"
#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/rig/expression_set.h"
#include "blendmetric/run/run_control.h"

namespace blendmetric {

struct ExperimentOptions {
  unsigned long seed = 1;
  double grid_step = 0.1;
  int count = 28;
  double min_distance = 0.001;
  // Given data instead of generated and simulated (empty: generate / simulate).
  std::filesystem::path expressions_file;
  std::filesystem::path responses_file;
  std::filesystem::path clusters_file;  // experimental clusters CSV: id,cluster
  // Columns of the expressions file that form the parametric description (globs, e.g.
  // "emo_*"); empty means the rig's own target weights.
  std::vector<std::string> parametric_columns;
  std::string observers;  // provenance text; default says "simulated observers"
  std::string face;       // provenance: the face (default: the rig's name)
  std::string protocol;   // provenance: how the judgments were collected
  SimulationOptions simulation;
  AggregationOptions aggregation;
  EvaluationOptions evaluation;
  // Splits of the expressions for the held-out-expressions Table 1 (70% train).
  int expression_repeats = 50;
  FeatureOptions features;
  // What the learned metric may weigh (StudyData::learned): by default the paper's 55
  // and the region features, scaled by the rig's span, and the learner chooses;
  // kPaper is the paper's pipeline (55 features, min-max over the expressions).
  LearnedFeatures learned = LearnedFeatures::kAll;
  // Renders one picture per expression into `dir` and returns their file names (one
  // per expression, in order). Set by the app, which has the renderer (core draws
  // nothing); empty: the report has no face thumbnails.
  std::function<std::vector<std::string>(const Rig&, const ExpressionSet&,
                                         const std::filesystem::path& dir)>
      thumbnails;
};

struct ExperimentSummary {
  int expressions = 0, triplets = 0, labels = 0, responses = 0;
  EvaluationResult evaluation;             // Table 1 over splits of the triplets
  EvaluationResult expression_evaluation;  // Table 1 over splits of the expressions
  double seconds = 0;
  std::filesystem::path index_html;
  Termination termination = Termination::kFailed;  // kCompleted once the report is written
  // One line: "28 expressions, 1638 triplets, ... labels; 12.3 s, completed".
  std::string brief_report() const;
};

// Runs everything and writes the report folder `out_dir` (index.html, figures as SVG,
// every table as CSV, metric.json, labels, quality report). The folder is assembled
// under a temporary name and renamed into place; an existing `out_dir` is replaced only
// if it is empty or an earlier experiment report. Progress reports the stage by name;
// cancelled (control.cancel), it throws Cancelled and writes nothing.
ExperimentSummary run_experiment(const Rig& rig, const ExperimentOptions& options,
                                 const std::filesystem::path& out_dir,
                                 const RunControl& control = {});

}  // namespace blendmetric
