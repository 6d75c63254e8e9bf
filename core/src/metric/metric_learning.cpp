#include "blendmetric/metric/metric_learning.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <stdexcept>

#include "blendmetric/features/region_features.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/judgments/triplet_credit.h"

namespace blendmetric {
namespace {

// -log P = softplus(-z) = log(1 + exp(-z)) and its derivative magnitude sigmoid(-z),
// from one exp(-|z|) without overflow.
struct LogisticLoss {
  double loss, slope;
};
LogisticLoss logistic_loss(double z) {
  const double e = std::exp(-std::abs(z));
  return {std::max(-z, 0.0) + std::log1p(e), z > 0 ? e / (1 + e) : 1 / (1 + e)};
}

void check_labels(const Eigen::MatrixXd& features, const std::vector<LabeledTriplet>& labels) {
  if (features.rows() == 0 || features.cols() == 0)
    throw InputError("features: no expressions or no features");
  if (!features.allFinite()) throw InputError("features: non-finite value");
  if (labels.empty()) throw InputError("labels: no triplets");
  const auto m = features.rows();
  for (size_t t = 0; t < labels.size(); ++t) {
    const LabeledTriplet& l = labels[t];
    const std::string where = "labels: triplet " + std::to_string(t + 1) + ": ";
    for (int i : {l.ref, l.a, l.c}) {
      if (i < 0 || i >= m) {
        throw InputError(where + "row " + std::to_string(i) + " outside the " + std::to_string(m) +
                         " feature rows");
      }
    }
    if (l.ref == l.a || l.ref == l.c || l.a == l.c)
      throw InputError(where + "needs three different rows");
    if (l.r != 0 && l.r != 1) throw InputError(where + "r must be 0 or 1");
  }
}

// Uniform [0, 1) from the top 53 bits of mt19937_64, whose output sequence the standard
// fixes (std::uniform_real_distribution is implementation-defined), so a seed gives the
// same start on every platform.
Eigen::VectorXd random_weights(int n, unsigned seed, double scale) {
  std::mt19937_64 rng(seed);
  Eigen::VectorXd w(n);
  for (int j = 0; j < n; ++j) w[j] = scale * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return w;
}

// L(u^2) and its gradient 2 u * dL/dw for Ceres' line-search minimiser.
class SquaredWeightObjective final : public ceres::FirstOrderFunction {
 public:
  explicit SquaredWeightObjective(const MetricObjective& objective) : objective_(objective) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Eigen::Map<const Eigen::VectorXd> u(parameters, NumParameters());
    const Eigen::VectorXd w = u.array().square();
    if (gradient == nullptr) {
      *cost = objective_.evaluate(w);
    } else {
      Eigen::VectorXd g;
      *cost = objective_.evaluate(w, &g);
      Eigen::Map<Eigen::VectorXd>(gradient, NumParameters()) = 2.0 * u.cwiseProduct(g);
    }
    return std::isfinite(*cost);
  }
  int NumParameters() const override { return objective_.num_weights(); }

 private:
  const MetricObjective& objective_;
};

}  // namespace

void use_region_learning(MetricLearningOptions& o, const std::vector<std::string>& names,
                         double euclidean_floor) {
  o.groups = learning_groups(names);
  o.floor.assign(names.size(), 0.0);
  for (size_t j = 0; j < names.size(); ++j) {
    if (names[j].rfind("region.face.shape.", 0) == 0) o.floor[j] = euclidean_floor;
  }
}

double nonzero_threshold(const Eigen::VectorXd& weights) {
  const double largest = weights.size() > 0 ? weights.maxCoeff() : 0.0;
  return kNonzeroWeightThreshold * std::max(1.0, largest);
}

int count_nonzero_weights(const Eigen::VectorXd& weights) {
  return static_cast<int>((weights.array() > nonzero_threshold(weights)).count());
}

double kkt_residual(const Eigen::VectorXd& weights, const Eigen::VectorXd& gradient) {
  double worst = 0;
  for (Eigen::Index j = 0; j < weights.size(); ++j) {
    worst = std::max(worst, weights[j] > 0 ? std::abs(gradient[j]) : std::max(0.0, -gradient[j]));
  }
  return worst;
}

std::vector<int> learning_groups(const std::vector<std::string>& names) {
  std::vector<int> out;
  std::map<std::string, int> index;
  for (const std::string& n : names) {
    const auto [it, added] = index.emplace(region_feature_group(n), static_cast<int>(index.size()));
    out.push_back(it->second);
  }
  return out;
}

namespace {

int check_groups(const std::vector<int>& groups, Eigen::Index features) {
  if (groups.empty()) return static_cast<int>(features);
  if (static_cast<Eigen::Index>(groups.size()) != features) {
    throw InputError("groups: " + std::to_string(groups.size()) + " entries for " +
                     std::to_string(features) + " features");
  }
  const int g = *std::max_element(groups.begin(), groups.end()) + 1;
  std::vector<char> used(static_cast<size_t>(std::max(g, 0)), 0);
  for (int x : groups) {
    if (x < 0) throw InputError("groups: negative group index");
    used[static_cast<size_t>(x)] = 1;
  }
  if (std::find(used.begin(), used.end(), 0) != used.end())
    throw InputError("groups: an empty group");
  return g;
}

}  // namespace

MetricObjective::MetricObjective(const Eigen::MatrixXd& features,
                                 const std::vector<LabeledTriplet>& labels, double lambda,
                                 const std::vector<int>& groups)
    : lambda_(lambda) {
  check_labels(features, labels);
  const int num_groups = check_groups(groups, features.cols());
  if (!std::isfinite(lambda) || lambda < 0) throw InputError("lambda: must be finite and >= 0");
  // Distinct unordered pairs, numbered in sorted order so the layout is deterministic.
  const std::int64_t m = features.rows();
  auto key = [m](int i, int j) { return std::min(i, j) * m + std::max(i, j); };
  std::vector<std::int64_t> keys;
  keys.reserve(2 * labels.size());
  for (const auto& l : labels) {
    keys.push_back(key(l.ref, l.a));
    keys.push_back(key(l.ref, l.c));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  pair_diffs_.setZero(static_cast<Eigen::Index>(keys.size()), num_groups);
  for (size_t p = 0; p < keys.size(); ++p) {
    const auto i = static_cast<Eigen::Index>(keys[p] / m),
               j = static_cast<Eigen::Index>(keys[p] % m);
    const Eigen::RowVectorXd d = (features.row(i) - features.row(j)).array().square();
    if (groups.empty()) {
      pair_diffs_.row(static_cast<Eigen::Index>(p)) = d;
    } else {
      for (Eigen::Index f = 0; f < d.size(); ++f)
        pair_diffs_(static_cast<Eigen::Index>(p), groups[static_cast<size_t>(f)]) += d[f];
    }
  }
  auto index = [&](int i, int j) {
    return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key(i, j)) - keys.begin());
  };
  for (const auto& l : labels) {
    pair_a_.push_back(index(l.ref, l.a));
    pair_c_.push_back(index(l.ref, l.c));
    sign_.push_back(l.r == 1 ? 1.0 : -1.0);
  }
}

// For r = 1, P = 1 / (1 + exp(D_a - D_c)) = sigmoid(z) with z = D_c - D_a; for r = 0 the
// roles swap, so z = s (D_c - D_a) with s = +-1 and -log P = softplus(-z). Then
// d(-log P)/dw = -sigmoid(-z) s (d_c / (2 D_c) - d_a / (2 D_a)), d = squared differences,
// accumulated per pair so the gradient is one product with the pair matrix.
double MetricObjective::evaluate(const Eigen::VectorXd& w, Eigen::VectorXd* gradient) const {
  if (w.size() != pair_diffs_.cols())
    throw std::invalid_argument("MetricObjective: wrong weight count");
  if (w.size() > 0 && w.minCoeff() < 0)
    throw std::invalid_argument("MetricObjective: negative weight");
  const Eigen::VectorXd dist = ((pair_diffs_ * w).array() + kDistanceEpsilon).sqrt();
  Eigen::VectorXd pair_coefficient;
  if (gradient != nullptr) pair_coefficient = Eigen::VectorXd::Zero(pair_diffs_.rows());
  double data = 0;
  for (size_t t = 0; t < pair_a_.size(); ++t) {
    const int pa = pair_a_[t], pc = pair_c_[t];
    const LogisticLoss l = logistic_loss(sign_[t] * (dist[pc] - dist[pa]));
    data += l.loss;
    if (gradient == nullptr) continue;
    const double g = l.slope * sign_[t];
    pair_coefficient[pa] += g / (2 * dist[pa]);
    pair_coefficient[pc] -= g / (2 * dist[pc]);
  }
  if (gradient != nullptr) {
    *gradient = pair_diffs_.transpose() * pair_coefficient;
    gradient->array() += lambda_;
  }
  return data + lambda_ * w.sum();
}

// Solver choice. Eq. 4 over w >= 0 is smooth, bound-constrained and non-convex (D is
// concave in w, so z = s (D_c - D_a) is neither). Two Ceres routes were measured on the
// recovery test problem (28 items, 55 features, 3000 triplets):
//  - ceres::Problem with SetParameterLowerBound(0) and TRUST_REGION (Levenberg-Marquardt
//    on residuals r_t = sqrt(2 (-log P_t + lambda sum(w) / T)), which reproduce L
//    exactly): it stalls. Ceres computes the step ignoring the bounds and then projects
//    it, but judges it against the unprojected model decrease, so with ~30 weights at
//    the bound and a positive gradient the step ratio stayed at 0.03 while the radius
//    shrank to nothing: it stopped with a KKT residual of 0.3 (L 1739.64), and its
//    dense 3000 x 55 Jacobian made each iteration about 3.5 ms.
//  - GradientProblemSolver (L-BFGS, Wolfe line search) on w = u^2, used here: L 1738.31
//    with a KKT residual below 1e-6 in about 100 iterations of ~60 us (one objective
//    and gradient evaluation each). The reparametrisation is exact, not a penalty: at a
//    local minimum in u, dL/du_j = 2 u_j dL/dw_j = 0, and where u_j = 0 the curvature
//    2 dL/dw_j must be >= 0, which are precisely the KKT conditions of Eq. 4 with w >= 0.
//    (u = 0 is stationary whatever the sign of dL/dw, but it is a saddle when the sign
//    is wrong, and a random start does not land on it.) Weights that reach 0 only
//    asymptotically (u_j -> 0) are set to exactly 0 at the end when their gradient is
//    positive, which cannot increase L to first order.
// w = exp(u) or softplus(u) would never reach 0. One thread keeps results reproducible.
LearnedMetric learn_metric(const Eigen::MatrixXd& features,
                           const std::vector<LabeledTriplet>& labels,
                           const MetricLearningOptions& options, MetricLearningSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  if (!(options.init_scale > 0) || !std::isfinite(options.init_scale)) {
    throw InputError("init_scale: must be finite and > 0");
  }
  const MetricObjective objective(features, labels, options.lambda, options.groups);
  const int f = objective.num_weights();
  if (!options.floor.empty() &&
      static_cast<Eigen::Index>(options.floor.size()) != features.cols()) {
    throw InputError("floor: " + std::to_string(options.floor.size()) + " entries for " +
                     std::to_string(features.cols()) + " features");
  }
  for (double v : options.floor) {
    if (!(v >= 0) || !std::isfinite(v)) throw InputError("floor: must be finite and >= 0");
  }
  Eigen::VectorXd w = random_weights(f, options.seed, options.init_scale);

  Eigen::VectorXd u = w.cwiseSqrt();
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_num_iterations = std::max(0, options.max_iterations);
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary ceres_summary;
  ceres::GradientProblem problem(new SquaredWeightObjective(objective));
  ceres::Solve(solver_options, problem, u.data(), &ceres_summary);
  w = u.array().square();
  // Weights the solver drove to (numerically) zero become exactly zero where L grows
  // with them (dL/dw_j > 0).
  Eigen::VectorXd g;
  objective.evaluate(w, &g);
  const double threshold = nonzero_threshold(w);
  for (int j = 0; j < f; ++j) {
    if (w[j] <= threshold && g[j] > 0) w[j] = 0;
  }
  objective.evaluate(w, &g);

  LearnedMetric metric;
  if (options.groups.empty()) {
    metric.weights = w;
  } else {
    metric.weights.resize(features.cols());
    for (Eigen::Index j = 0; j < features.cols(); ++j)
      metric.weights[j] = w[options.groups[static_cast<size_t>(j)]];
  }
  for (size_t j = 0; j < options.floor.size(); ++j)
    metric.weights[static_cast<Eigen::Index>(j)] += options.floor[j];
  metric.lambda = options.lambda;
  metric.software = std::string("blendmetric ") + BLENDMETRIC_VERSION;
  MetricTraining& tr = metric.training;
  tr.objective = objective.evaluate(w);
  tr.iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  tr.nonzero = count_nonzero_weights(metric.weights);
  tr.tuples = objective.num_triplets();
  tr.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  tr.seed = static_cast<int>(options.seed);
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary != nullptr) {
    static_cast<MetricTraining&>(*summary) = tr;
    summary->message = ceres_summary.message;
    summary->kkt_residual = kkt_residual(w, g);
  }
  return metric;
}

double prediction_accuracy(const Eigen::VectorXd& weights, const Eigen::MatrixXd& features,
                           const std::vector<LabeledTriplet>& labels) {
  if (labels.empty()) return 0;
  check_labels(features, labels);
  if (weights.size() != features.cols()) {
    throw InputError("weights: " + std::to_string(weights.size()) + " entries for " +
                     std::to_string(features.cols()) + " features");
  }
  // Comparing squared distances is the same decision as comparing distances.
  auto q = [&](int i, int j) {
    return weights.dot((features.row(i) - features.row(j)).array().square().matrix().transpose());
  };
  double correct = 0;
  for (const auto& l : labels) correct += triplet_credit(l, q(l.ref, l.a), q(l.ref, l.c));
  return correct / static_cast<double>(labels.size());
}

}  // namespace blendmetric
