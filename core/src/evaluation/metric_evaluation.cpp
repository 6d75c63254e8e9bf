#include "blendmetric/evaluation/metric_evaluation.h"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/features/region_features.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"

namespace blendmetric {
namespace {

std::vector<LabeledTriplet> pick(const std::vector<LabeledTriplet>& labels,
                                 const std::vector<int>& idx) {
  std::vector<LabeledTriplet> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(labels[static_cast<size_t>(i)]);
  return out;
}

// The labels whose three expressions are all in `in` (a mask over expressions).
std::vector<int> labels_within(const std::vector<LabeledTriplet>& labels,
                               const std::vector<char>& in) {
  std::vector<int> out;
  for (size_t i = 0; i < labels.size(); ++i) {
    const LabeledTriplet& l = labels[i];
    if (in[static_cast<size_t>(l.ref)] && in[static_cast<size_t>(l.a)] &&
        in[static_cast<size_t>(l.c)]) {
      out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

// Split `rep` of the evaluation: of the labels, or of the expressions (then the train
// and test labels are those wholly inside each part; the seed moves on until the test
// part has a label and the training part enough for the folds).
Split split_of(const StudyData& d, const EvaluationOptions& o, int rep,
               std::vector<int>* train_expressions) {
  const int n = static_cast<int>(d.labels.size());
  if (o.unit == SplitUnit::kTriplets) {
    return random_split(n, o.train_share, o.seed + static_cast<unsigned long>(rep));
  }
  const int m = static_cast<int>(d.ids.size());
  for (unsigned long attempt = 0; attempt < 1000; ++attempt) {
    const Split e = random_split(m, o.expression_train_share,
                                 o.seed + 1000003UL * static_cast<unsigned long>(rep) + attempt);
    std::vector<char> train(static_cast<size_t>(m), 0), test(static_cast<size_t>(m), 0);
    for (int i : e.train) train[static_cast<size_t>(i)] = 1;
    for (int i : e.test) test[static_cast<size_t>(i)] = 1;
    Split s{labels_within(d.labels, train), labels_within(d.labels, test)};
    if (!s.test.empty() && s.train.size() >= static_cast<size_t>(2 * o.folds)) {
      if (train_expressions) *train_expressions = e.train;
      return s;
    }
  }
  throw InputError(
      "labels: no split of the " + std::to_string(m) +
      " expressions leaves labels wholly inside both parts; too few expressions or labels");
}

// The folds that choose lambda on a training part: k folds of its labels, or, when the
// split holds out expressions, k random halvings of its expressions (each fold's test
// labels wholly inside one half, its training labels wholly inside the other), so lambda
// is chosen for new faces too. Halves, not k-folds: a fifth of 20 expressions holds
// almost no whole triplet. Folds without a test or training label are dropped.
std::vector<Split> lambda_folds(const StudyData& d, const EvaluationOptions& o, const Split& split,
                                const std::vector<int>& train_expressions, unsigned long seed) {
  if (o.unit == SplitUnit::kTriplets) return k_folds(split.train, o.folds, seed);
  std::vector<Split> out;
  const size_t m = d.ids.size();
  const int count = static_cast<int>(train_expressions.size());
  for (int f = 0; f < o.folds; ++f) {
    const Split half = random_split(count, 0.5, seed + static_cast<unsigned long>(f));
    std::vector<char> in(m, 0), out_of(m, 0);
    for (int i : half.train) in[static_cast<size_t>(train_expressions[static_cast<size_t>(i)])] = 1;
    for (int i : half.test)
      out_of[static_cast<size_t>(train_expressions[static_cast<size_t>(i)])] = 1;
    Split s{labels_within(d.labels, in), labels_within(d.labels, out_of)};
    if (!s.train.empty() && !s.test.empty()) out.push_back(std::move(s));
  }
  if (out.empty())
    throw InputError(
        "labels: too few expressions to cross-validate lambda on held-out expressions");
  return out;
}

// Groups of the features followed by `params` parametric columns, each its own group.
std::vector<int> with_params(std::vector<int> groups, int params) {
  if (groups.empty()) return groups;
  const int next = *std::max_element(groups.begin(), groups.end()) + 1;
  for (int p = 0; p < params; ++p) groups.push_back(next + p);
  return groups;
}

// Distances under a metric learned on `train` with `lambda`.
Eigen::MatrixXd learned_distances(const Eigen::MatrixXd& f,
                                  const std::vector<LabeledTriplet>& labels,
                                  const std::vector<int>& train, double lambda,
                                  const MetricLearningOptions& base) {
  MetricLearningOptions o = base;
  o.lambda = lambda;
  const LearnedMetric m = learn_metric(f, pick(labels, train), o);
  return weighted_feature_distance_matrix(f, m.weights);
}

// Test accuracy of a metric learned on `train` with `lambda`, evaluated on `test`.
double learned_accuracy(const Eigen::MatrixXd& f, const std::vector<LabeledTriplet>& labels,
                        const std::vector<int>& train, const std::vector<int>& test, double lambda,
                        const MetricLearningOptions& base) {
  return prediction_accuracy(learned_distances(f, labels, train, lambda, base), labels, test);
}

}  // namespace

const char* to_string(LearnedFeatures f) {
  switch (f) {
    case LearnedFeatures::kPaper:
      return "paper";
    case LearnedFeatures::kRegions:
      return "regions";
    case LearnedFeatures::kAll:
      return "all";
  }
  return "paper";
}

LearnedFeatures parse_learned_features(const std::string& text, const std::string& field) {
  for (LearnedFeatures f :
       {LearnedFeatures::kPaper, LearnedFeatures::kRegions, LearnedFeatures::kAll}) {
    if (text == to_string(f)) return f;
  }
  throw InputError(field + ": must be paper, regions or all, not '" + text + "'");
}

AttributeMask parse_attribute_list(const std::string& text, const std::string& field) {
  AttributeMask mask{};
  if (text.empty()) return mask;
  // The attribute names, from the features' "<attribute>.mean" names.
  std::vector<std::string> attributes;
  for (int a = 0; a < kNumAttributes; ++a) {
    const std::string& first = feature_names()[static_cast<size_t>(a * kNumStatistics)];
    attributes.push_back(first.substr(0, first.find('.')));
  }
  // Every item between commas counts, so "saliency," names an empty attribute.
  for (size_t start = 0; start <= text.size();) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string name = text.substr(start, end - start);
    const auto found = std::find(attributes.begin(), attributes.end(), name);
    if (found == attributes.end()) {
      std::string known;
      for (const std::string& a : attributes) known += (known.empty() ? "" : ", ") + a;
      throw InputError(field + ": '" + name + "' is no attribute (" + known + ")");
    }
    mask[static_cast<size_t>(found - attributes.begin())] = true;
    start = end + 1;
  }
  return mask;
}

void zero_unweighed_columns(Eigen::MatrixXd& normalized, const std::vector<std::string>& names,
                            LearnedFeatures which, const AttributeMask& without) {
  for (size_t j = 0; j < names.size() && static_cast<Eigen::Index>(j) < normalized.cols(); ++j) {
    const bool region = is_region_feature(names[j]);
    const bool dropped =
        j < static_cast<size_t>(kNumFeatures) && without[j / static_cast<size_t>(kNumStatistics)];
    if ((which == LearnedFeatures::kPaper && region) ||
        (which == LearnedFeatures::kRegions && !region) || dropped) {
      normalized.col(static_cast<Eigen::Index>(j)).setZero();
    }
  }
}

Split evaluation_split(const StudyData& d, const EvaluationOptions& o, int rep,
                       std::vector<int>* train_expressions) {
  return split_of(d, o, rep, train_expressions);
}

Eigen::MatrixXd normalized_features(const StudyData& d) {
  Eigen::MatrixXd f = d.features;
  if (d.ranges) {
    apply_ranges(*d.ranges, f);
  } else {
    f = normalized_features(d.features);
  }
  zero_unweighed_columns(f, d.feature_names, d.learned, d.without);
  return f;
}

Eigen::MatrixXd normalized_features(const Eigen::MatrixXd& raw) {
  Eigen::MatrixXd f = raw;
  apply_ranges(fit_ranges(raw, std::vector<std::string>(static_cast<size_t>(raw.cols()))), f);
  return f;
}

double cross_validated_accuracy(const Eigen::MatrixXd& f, const std::vector<LabeledTriplet>& labels,
                                int folds, unsigned long seed,
                                const MetricLearningOptions& learning,
                                const Eigen::MatrixXd* baseline, double* baseline_accuracy) {
  std::vector<int> all(labels.size());
  std::iota(all.begin(), all.end(), 0);
  double acc = 0, base = 0;
  const auto split = k_folds(all, folds, seed);
  for (const Split& fold : split) {
    acc += learned_accuracy(f, labels, fold.train, fold.test, learning.lambda, learning);
    if (baseline) base += prediction_accuracy(*baseline, labels, fold.test);
  }
  if (baseline_accuracy) *baseline_accuracy = base / static_cast<double>(split.size());
  return acc / static_cast<double>(split.size());
}

std::string EvaluationResult::brief_report() const {
  char line[256];
  std::snprintf(line, sizeof line, "Table 1 over %d split%s of the %s (%d train, %d test): %s",
                repeats, repeats == 1 ? "" : "s",
                unit == SplitUnit::kExpressions ? "expressions" : "triplets", train_tuples,
                test_tuples, to_string(termination));
  std::string out = line;
  if (!message.empty()) out += " (" + message + ")";
  return out;
}

EvaluationResult evaluate_metrics(const StudyData& d, const EvaluationOptions& o,
                                  const RunControl& control) {
  const int n = static_cast<int>(d.labels.size());
  if (n < 2 * o.folds) {
    throw InputError("labels: " + std::to_string(n) + " labelled triplets are too few for " +
                     std::to_string(o.folds) + "-fold cross-validation");
  }
  if (o.lambdas.empty()) throw InputError("--lambda: the grid is empty");
  const Eigen::MatrixXd f = normalized_features(d);
  Eigen::MatrixXd fp(f.rows(), f.cols() + d.params.cols());
  fp << f, normalized_features(d.params);
  // A region's modes and halves share a weight (identity groups for the paper's 55).
  MetricLearningOptions learning[2] = {o.learning, o.learning};
  if (d.learned != LearnedFeatures::kPaper) {
    use_region_learning(learning[0], d.feature_names, o.euclidean_floor);
    learning[1].groups = with_params(learning[0].groups, static_cast<int>(d.params.cols()));
    learning[1].floor = learning[0].floor;
    learning[1].floor.resize(learning[1].floor.size() + static_cast<size_t>(d.params.cols()), 0.0);
  }
  const Eigen::MatrixXd& D_euclid = d.euclidean;
  const Eigen::MatrixXd D_param = parametric_distance_matrix(d.params);
  const Eigen::MatrixXd D_dom = dominant_target_distance_matrix(d.params);
  const Eigen::MatrixXd D_uniform =
      weighted_feature_distance_matrix(f, Eigen::VectorXd::Ones(f.cols()));

  EvaluationResult r;
  r.repeats = o.repeats;
  r.unit = o.unit;
  double train_sum = 0, test_sum = 0;
  const char* names[] = {"Euclidean",      "Parametric", "Dominant target",
                         "Uniform weight", "Perceptual", "Perceptual + parametric"};
  std::vector<std::vector<double>> test(6), cv(6);
  // Per source of the labels (a panel): test accuracies of each metric.
  const size_t num_sources = d.sources.size();
  if (num_sources > 0 && d.label_source.size() != d.labels.size()) {
    throw InputError("labels: " + std::to_string(d.label_source.size()) + " sources for " +
                     std::to_string(d.labels.size()) + " labels");
  }
  std::vector<std::vector<std::vector<double>>> source_test(num_sources,
                                                            std::vector<std::vector<double>>(6));
  std::vector<std::vector<double>> lambda_cv(o.lambdas.size());
  const int total = o.repeats * (static_cast<int>(o.lambdas.size()) * o.folds * 2 + 2);
  int done = 0;
  auto tick = [&] {
    ++done;
    control.report("evaluate", static_cast<double>(done) / std::max(1, total));
  };
  // Cancelled: the splits finished so far stand (their intervals are wider).
  int completed = 0;
  for (int rep = 0; rep < o.repeats && !control.cancelled(); ++rep, ++completed) {
    std::vector<int> train_expressions;
    const Split split = split_of(d, o, rep, &train_expressions);
    if (split.test.empty() || split.train.size() < static_cast<size_t>(o.folds)) {
      throw InputError("labels: the 70/30 split leaves an empty part");
    }
    train_sum += static_cast<double>(split.train.size());
    test_sum += static_cast<double>(split.test.size());
    r.train_tuples = static_cast<int>(split.train.size());
    r.test_tuples = static_cast<int>(split.test.size());
    const auto folds = lambda_folds(d, o, split, train_expressions,
                                    o.seed * 7919 + static_cast<unsigned long>(rep));
    // Cross-validate each lambda for both learned metrics; keep the best mean.
    double best[2] = {-1, -1}, best_lambda[2] = {o.lambdas[0], o.lambdas[0]};
    for (size_t li = 0; li < o.lambdas.size(); ++li) {
      for (int which = 0; which < 2; ++which) {
        const Eigen::MatrixXd& feats = which == 0 ? f : fp;
        double acc = 0;
        for (const Split& fold : folds) {
          acc += learned_accuracy(feats, d.labels, fold.train, fold.test, o.lambdas[li],
                                  learning[which]);
          tick();
        }
        acc /= static_cast<double>(folds.size());
        if (which == 0) lambda_cv[li].push_back(acc);
        if (acc > best[which]) {
          best[which] = acc;
          best_lambda[which] = o.lambdas[li];
        }
      }
    }
    cv[4].push_back(best[0]);
    cv[5].push_back(best[1]);
    const Eigen::MatrixXd D_perc =
        learned_distances(f, d.labels, split.train, best_lambda[0], learning[0]);
    tick();
    const Eigen::MatrixXd D_perc_param =
        learned_distances(fp, d.labels, split.train, best_lambda[1], learning[1]);
    tick();
    const Eigen::MatrixXd* matrices[] = {&D_euclid,  &D_param, &D_dom,
                                         &D_uniform, &D_perc,  &D_perc_param};
    for (int m = 0; m < 6; ++m) {
      test[m].push_back(prediction_accuracy(*matrices[m], d.labels, split.test));
      if (m < 4) cv[m].push_back(prediction_accuracy(*matrices[m], d.labels, split.train));
    }
    for (size_t src = 0; src < num_sources; ++src) {
      std::vector<int> part;
      for (int i : split.test) {
        if (d.label_source[static_cast<size_t>(i)] == static_cast<int>(src)) part.push_back(i);
      }
      if (part.empty()) continue;
      for (int m = 0; m < 6; ++m)
        source_test[src][static_cast<size_t>(m)].push_back(
            prediction_accuracy(*matrices[m], d.labels, part));
    }
  }
  r.repeats = completed;
  r.termination = completed == o.repeats ? Termination::kCompleted : Termination::kCancelled;
  if (completed < o.repeats) {
    r.message = "cancelled after " + std::to_string(completed) + " of " +
                std::to_string(o.repeats) + " splits";
  }
  if (o.unit == SplitUnit::kExpressions && completed > 0) {
    r.train_tuples = static_cast<int>(std::lround(train_sum / completed));
    r.test_tuples = static_cast<int>(std::lround(test_sum / completed));
  }
  for (int m = 0; m < 6; ++m) {
    r.table1.push_back({names[m], test[m], mean_interval95(test[m]), mean_interval95(cv[m])});
  }
  for (size_t src = 0; src < num_sources; ++src) {
    std::vector<MetricScore> t;
    for (int m = 0; m < 6; ++m) {
      const auto& v = source_test[src][static_cast<size_t>(m)];
      t.push_back({names[m], v, mean_interval95(v), Interval{}});
    }
    r.by_source.emplace_back(d.sources[src], std::move(t));
  }
  double best = -1;
  for (size_t li = 0; li < o.lambdas.size(); ++li) {
    const Interval i = mean_interval95(lambda_cv[li]);
    r.lambda_cv.emplace_back(o.lambdas[li], i);
    if (i.mean > best) {
      best = i.mean;
      r.chosen_lambda = o.lambdas[li];
    }
  }
  return r;
}

}  // namespace blendmetric
