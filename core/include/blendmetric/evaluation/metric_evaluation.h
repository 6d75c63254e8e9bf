// The paper's evaluation protocol (4.1-4.2) for the six metrics of Table 1 —
// Euclidean, parametric, dominant target, uniform weight, perceptual and perceptual +
// parametric — repeated over seeded 70/30 splits so differences can be told from noise,
// with 5-fold cross-validation on each training part to choose lambda.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/evaluation/prediction_accuracy.h"
#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/metric/metric_learning.h"
#include "blendmetric/run/run_control.h"
#include "blendmetric/run/termination.h"

namespace blendmetric {

// Which features a learned metric may weigh: the paper's 55 (min-max over the study's
// expressions, as in the paper), the region features only, or both; the last two are
// scaled by the rig's span (rig_span.h).
enum class LearnedFeatures { kPaper, kRegions, kAll };
// "paper", "regions", "all"; parse throws InputError naming `field` otherwise.
const char* to_string(LearnedFeatures f);
LearnedFeatures parse_learned_features(const std::string& text, const std::string& field);
// Attributes named in `text`, comma-separated ("saliency", "k_gauss,k_mean"; "" is none).
// Throws InputError naming `field` and the name that is no attribute.
AttributeMask parse_attribute_list(const std::string& text, const std::string& field);
// Sets to 0 the columns of `normalized` (named `names`) that `which` may not weigh, and
// the paper's statistics of the attributes in `without`: a zero column only pays lambda
// in Eq. 4, so the solver gives it weight exactly 0.
void zero_unweighed_columns(Eigen::MatrixXd& normalized, const std::vector<std::string>& names,
                            LearnedFeatures which, const AttributeMask& without = {});

// Everything the evaluation needs about one study.
struct StudyData {
  std::vector<std::string> ids;  // expression ids (M)
  Eigen::MatrixXd euclidean;     // M x M mean vertex distances
  Eigen::MatrixXd features;      // M x F raw features (normalised inside)
  std::vector<std::string> feature_names;
  Eigen::MatrixXd params;  // M x P parametric description (blend weights)
  std::vector<std::string> param_names;
  std::vector<LabeledTriplet> labels;
  // How the features are normalised: these ranges (the rig's span) when set, else
  // min-max over the M rows (the paper); which of them may be weighed; and their
  // learning groups (learning_groups(feature_names)).
  std::optional<FeatureRanges> ranges;
  LearnedFeatures learned = LearnedFeatures::kPaper;
  AttributeMask without{};  // attributes whose statistics are not weighed either
  // Optional: where the labels came from (panels learned together): names, and an
  // index into them per label. Table 1 is then also reported per source.
  std::vector<std::string> sources;
  std::vector<int> label_source;
};

// The study's features normalised as StudyData says, unweighed columns 0.
Eigen::MatrixXd normalized_features(const StudyData& data);

// What a split holds out: triplets (the paper's 70/30 of the labels; test triplets may
// share expressions with training ones), or expressions (a share of the expressions
// trains, and every test triplet is made of three of the others, never seen in
// training: the figure that predicts judgments of new faces; lambda is then chosen on
// `folds` random halvings of the training expressions, train on one half, test on the
// other).
enum class SplitUnit { kTriplets, kExpressions };

struct EvaluationOptions {
  double train_share = 0.7;
  int folds = 5;
  std::vector<double> lambdas = {0.1};  // grid searched by cross-validation
  int repeats = 10;                     // seeded splits seed, seed+1, ...
  unsigned long seed = 1;
  SplitUnit unit = SplitUnit::kTriplets;
  // With SplitUnit::kExpressions: the share of expressions that trains. A split whose
  // test part has no triplet is drawn again with the next seed.
  double expression_train_share = 0.7;
  MetricLearningOptions learning;
  // For region-aware learning: the Euclidean floor (use_region_learning) added to every
  // learned metric after its solve.
  double euclidean_floor = 0;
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
  double chosen_lambda = 0.1;  // the lambda with the best mean CV accuracy
  int repeats = 0;
  int train_tuples = 0, test_tuples = 0;  // of the last split (mean over splits for expressions)
  SplitUnit unit = SplitUnit::kTriplets;
  // With StudyData::sources: the test accuracies over each source's test labels (splits
  // whose test part has none of a source's labels are left out of its mean; cv unset).
  std::vector<std::pair<std::string, std::vector<MetricScore>>> by_source;
  Termination termination = Termination::kCompleted;  // kCancelled: `repeats` splits ran
  std::string message;
  // One line: "Table 1 over 10 splits of the triplets (1260 train, 540 test): completed".
  std::string brief_report() const;
};

// Min-max normalised features (over the M rows) with the parameters appended, for the
// perceptual + parametric metric.
Eigen::MatrixXd normalized_features(const Eigen::MatrixXd& raw);

// Mean k-fold cross-validated accuracy of the perceptual metric over all `labels`
// (folds seeded by `seed`), each fold learned with `learning`; `euclidean` (optional)
// receives the accuracy of matrix `baseline` on the same test folds.
double cross_validated_accuracy(const Eigen::MatrixXd& normalized_features,
                                const std::vector<LabeledTriplet>& labels, int folds,
                                unsigned long seed, const MetricLearningOptions& learning,
                                const Eigen::MatrixXd* baseline = nullptr,
                                double* baseline_accuracy = nullptr);

// Split `repeat` of the protocol: label indices that train and test. For
// SplitUnit::kExpressions the expressions are split (seed moving on until the test part
// has a label and the training part 2 x folds) and `train_expressions` (optional)
// receives the training expressions. Throws InputError when no split works.
Split evaluation_split(const StudyData& data, const EvaluationOptions& options, int repeat,
                       std::vector<int>* train_expressions = nullptr);

// Runs the protocol, reporting progress as stage "evaluate". Cancelled (control.cancel),
// it stops after the split in progress and the result covers the splits done
// (termination kCancelled).
EvaluationResult evaluate_metrics(const StudyData& data, const EvaluationOptions& options,
                                  const RunControl& control = {});

}  // namespace blendmetric
