#include "blendmetric/evaluation/metric_evaluation.h"

#include <numeric>

#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"

namespace blendmetric {
namespace {

std::vector<LabeledTriplet> pick(const std::vector<LabeledTriplet>& labels, const std::vector<int>& idx) {
  std::vector<LabeledTriplet> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(labels[static_cast<size_t>(i)]);
  return out;
}

// Test accuracy of a metric learned on `train` with `lambda`, evaluated on `test`.
double learned_accuracy(const Eigen::MatrixXd& f, const std::vector<LabeledTriplet>& labels,
                        const std::vector<int>& train, const std::vector<int>& test, double lambda,
                        const MetricLearningOptions& base) {
  MetricLearningOptions o = base;
  o.lambda = lambda;
  const LearnedMetric m = learn_metric(f, pick(labels, train), o);
  return prediction_accuracy(weighted_feature_distance_matrix(f, m.weights), labels, test);
}

}  // namespace

Eigen::MatrixXd normalized_features(const Eigen::MatrixXd& raw) {
  Eigen::MatrixXd f = raw;
  apply_ranges(fit_ranges(raw, std::vector<std::string>(static_cast<size_t>(raw.cols()))), f);
  return f;
}

double cross_validated_accuracy(const Eigen::MatrixXd& f, const std::vector<LabeledTriplet>& labels, int folds,
                                unsigned long seed, const MetricLearningOptions& learning, const Eigen::MatrixXd* baseline,
                                double* baseline_accuracy) {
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

EvaluationResult evaluate_metrics(const StudyData& d, const EvaluationOptions& o,
                                  const std::function<void(int, int)>& progress) {
  const int n = static_cast<int>(d.labels.size());
  if (n < 2 * o.folds) {
    throw InputError("labels: " + std::to_string(n) + " labelled triplets are too few for " +
                     std::to_string(o.folds) + "-fold cross-validation");
  }
  if (o.lambdas.empty()) throw InputError("--lambda: the grid is empty");
  const Eigen::MatrixXd f = normalized_features(d.features);
  Eigen::MatrixXd fp(f.rows(), f.cols() + d.params.cols());
  fp << f, normalized_features(d.params);
  const Eigen::MatrixXd& D_euclid = d.euclidean;
  const Eigen::MatrixXd D_param = parametric_distance_matrix(d.params);
  const Eigen::MatrixXd D_dom = dominant_target_distance_matrix(d.params);
  const Eigen::MatrixXd D_uniform = weighted_feature_distance_matrix(f, Eigen::VectorXd::Ones(f.cols()));

  EvaluationResult r;
  r.repeats = o.repeats;
  const char* names[] = {"Euclidean", "Parametric", "Dominant target", "Uniform weight", "Perceptual",
                         "Perceptual + parametric"};
  std::vector<std::vector<double>> test(6), cv(6);
  std::vector<std::vector<double>> lambda_cv(o.lambdas.size());
  const int total = o.repeats * (static_cast<int>(o.lambdas.size()) * o.folds * 2 + 2);
  int done = 0;
  auto tick = [&] {
    ++done;
    if (progress) progress(done, total);
  };
  for (int rep = 0; rep < o.repeats; ++rep) {
    const Split split = random_split(n, o.train_share, o.seed + static_cast<unsigned long>(rep));
    if (split.test.empty() || split.train.size() < static_cast<size_t>(o.folds)) {
      throw InputError("labels: the 70/30 split leaves an empty part");
    }
    r.train_tuples = static_cast<int>(split.train.size());
    r.test_tuples = static_cast<int>(split.test.size());
    const auto folds = k_folds(split.train, o.folds, o.seed * 7919 + static_cast<unsigned long>(rep));
    // Cross-validate each lambda for both learned metrics; keep the best mean.
    double best[2] = {-1, -1}, best_lambda[2] = {o.lambdas[0], o.lambdas[0]};
    for (size_t li = 0; li < o.lambdas.size(); ++li) {
      for (int which = 0; which < 2; ++which) {
        const Eigen::MatrixXd& feats = which == 0 ? f : fp;
        double acc = 0;
        for (const Split& fold : folds) {
          acc += learned_accuracy(feats, d.labels, fold.train, fold.test, o.lambdas[li], o.learning);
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
    test[4].push_back(learned_accuracy(f, d.labels, split.train, split.test, best_lambda[0], o.learning));
    tick();
    test[5].push_back(learned_accuracy(fp, d.labels, split.train, split.test, best_lambda[1], o.learning));
    tick();
    const Eigen::MatrixXd* baselines[] = {&D_euclid, &D_param, &D_dom, &D_uniform};
    for (int b = 0; b < 4; ++b) {
      test[b].push_back(prediction_accuracy(*baselines[b], d.labels, split.test));
      cv[b].push_back(prediction_accuracy(*baselines[b], d.labels, split.train));
    }
  }
  for (int m = 0; m < 6; ++m) {
    r.table1.push_back({names[m], test[m], mean_interval95(test[m]), mean_interval95(cv[m])});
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
