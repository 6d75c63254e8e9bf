#include "blendmetric/metric/metric_learning.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "blendmetric/io/input_error.h"
#include "support/simulated_triplets.h"

namespace blendmetric {
namespace {

using testing::simulate_triplets;
using testing::SimulatedTriplets;
using testing::weighted_distance;

// Average ranks (ties share the mean of their positions), 1-based.
Eigen::VectorXd ranks(const Eigen::VectorXd& v) {
  const auto n = v.size();
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(), [&](auto i, auto j) { return v[i] < v[j]; });
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n;) {
    Eigen::Index j = i;
    while (j + 1 < n && v[order[j + 1]] == v[order[i]]) ++j;
    for (Eigen::Index k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
    i = j + 1;
  }
  return r;
}

// Spearman's rho: the Pearson correlation of the average ranks.
double spearman(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Eigen::VectorXd rx = ranks(x).array() - ranks(x).mean();
  const Eigen::VectorXd ry = ranks(y).array() - ranks(y).mean();
  return rx.dot(ry) / std::sqrt(rx.squaredNorm() * ry.squaredNorm());
}

// Eq. 4 written out term by term with Eqs. 5 and 6 (exact square root).
double direct_objective(const Eigen::VectorXd& w, const Eigen::MatrixXd& f,
                        const std::vector<LabeledTriplet>& labels, double lambda) {
  double sum = 0;
  for (const auto& t : labels) {
    const double p_a =
        1.0 /
        (1.0 + std::exp(weighted_distance(w, f, t.ref, t.a) - weighted_distance(w, f, t.ref, t.c)));
    sum -= std::log(t.r == 1 ? p_a : 1.0 - p_a);
  }
  return sum + lambda * w.cwiseAbs().sum();
}

Eigen::VectorXd random_interior_weights(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::VectorXd w(n);
  for (int j = 0; j < n; ++j) w[j] = 0.1 + testing::uniform01(rng);
  return w;
}

// The recovery problem: 28 items (the paper's count) x 55 features, 15 true non-zero
// weights in [8, 80), all 9828 triplets, labels drawn from the logistic model (the true
// metric itself predicts only about 80% of them, close to the paper's 83%).
const SimulatedTriplets& recovery_problem() {
  static const SimulatedTriplets s = simulate_triplets(28, 55, 15, 0, 20230917, 8.0, 80.0);
  return s;
}

// KKT conditions of min L(w) s.t. w >= 0: dL/dw_j = 0 where w_j > 0 and dL/dw_j >= 0
// where w_j = 0. Returns the largest violation.
double kkt_violation(const Eigen::VectorXd& w, const Eigen::VectorXd& g) {
  double worst = 0;
  for (Eigen::Index j = 0; j < w.size(); ++j)
    worst = std::max(worst, w[j] > 0 ? std::abs(g[j]) : -g[j]);
  return worst;
}

TEST(MetricObjective, MatchesEquationsFourToSix) {
  const auto s = simulate_triplets(9, 6, 4, 60, 7);
  const Eigen::VectorXd w = random_interior_weights(6, 3);
  for (double lambda : {0.0, 0.1, 2.5}) {
    const MetricObjective objective(s.features, s.labels, lambda);
    EXPECT_EQ(objective.num_triplets(), 60);
    const double expected = direct_objective(w, s.features, s.labels, lambda);
    EXPECT_NEAR(objective.evaluate(w), expected, 1e-10 * expected);
  }
}

TEST(MetricObjective, GradientMatchesCentralDifferences) {
  auto s = simulate_triplets(10, 8, 5, 120, 11);
  // Two items with identical features exercise the distance guard (their pair has zero
  // squared difference for every w).
  s.features.row(1) = s.features.row(0);
  s.labels.push_back({0, 1, 2, 0, 0, 0});
  s.labels.push_back({2, 0, 1, 1, 0, 0});
  const MetricObjective objective(s.features, s.labels, 0.1);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Eigen::VectorXd w = random_interior_weights(8, seed);
    Eigen::VectorXd g;
    objective.evaluate(w, &g);
    ASSERT_EQ(g.size(), 8);
    for (int j = 0; j < 8; ++j) {
      const double h = 1e-5;
      Eigen::VectorXd wp = w, wm = w;
      wp[j] += h;
      wm[j] -= h;
      const double fd = (objective.evaluate(wp) - objective.evaluate(wm)) / (2 * h);
      EXPECT_NEAR(g[j], fd, 1e-6 * (1 + std::abs(fd))) << "weight " << j;
    }
  }
}

TEST(MetricObjective, RejectsBadInput) {
  Eigen::MatrixXd f = Eigen::MatrixXd::Random(4, 3);
  EXPECT_THROW(MetricObjective(f, {{0, 1, 4, 1, 0, 0}}, 0.1), InputError);  // row 4 of 4
  EXPECT_THROW(MetricObjective(f, {{0, 1, 1, 1, 0, 0}}, 0.1), InputError);  // repeated row
  EXPECT_THROW(MetricObjective(f, {{0, 1, 2, 2, 0, 0}}, 0.1), InputError);  // r = 2
  EXPECT_THROW(MetricObjective(f, {}, 0.1), InputError);
  EXPECT_THROW(MetricObjective(f, {{0, 1, 2, 1, 0, 0}}, -1.0), InputError);
  f(2, 1) = std::nan("");
  EXPECT_THROW(MetricObjective(f, {{0, 1, 2, 1, 0, 0}}, 0.1), InputError);
  const MetricObjective ok(Eigen::MatrixXd::Random(4, 3), {{0, 1, 2, 1, 0, 0}}, 0.1);
  EXPECT_THROW(ok.evaluate(Eigen::VectorXd::Ones(2)), std::invalid_argument);
  EXPECT_THROW(ok.evaluate(-Eigen::VectorXd::Ones(3)), std::invalid_argument);
}

TEST(PredictionAccuracy, CountsAgreementAndHalvesTies) {
  // Items on a line at 0, 1 and 3: for reference 0, item 1 is closer than item 2.
  Eigen::MatrixXd f(3, 2);
  f << 0, 5, 1, 5, 3, 5;
  const std::vector<LabeledTriplet> labels = {
      {0, 1, 2, 1, 0, 0}, {0, 2, 1, 1, 0, 0}, {0, 2, 1, 0, 0, 0}, {2, 1, 0, 1, 0, 0}};
  EXPECT_DOUBLE_EQ(prediction_accuracy(Eigen::Vector2d(1, 0), f, labels), 0.75);
  // Only the constant feature weighted: every triplet ties.
  EXPECT_DOUBLE_EQ(prediction_accuracy(Eigen::Vector2d(0, 3), f, labels), 0.5);
  EXPECT_THROW(prediction_accuracy(Eigen::Vector3d(1, 0, 0), f, labels), InputError);
}

TEST(MetricLearning, RecoversTheTrueWeightsFromNoisyLabels) {
  const auto& s = recovery_problem();
  const size_t n_train = s.labels.size() * 7 / 10;  // the paper's 70/30 split
  const std::vector<LabeledTriplet> train(s.labels.begin(),
                                          s.labels.begin() + static_cast<long>(n_train));
  const std::vector<LabeledTriplet> test(s.labels.begin() + static_cast<long>(n_train),
                                         s.labels.end());
  MetricLearningSummary summary;
  const LearnedMetric m = learn_metric(s.features, train, {}, &summary);
  EXPECT_TRUE(summary.converged) << summary.message;
  EXPECT_EQ(summary.tuples, static_cast<int>(n_train));
  EXPECT_EQ(m.training.tuples, summary.tuples);
  EXPECT_EQ(m.training.nonzero, summary.nonzero);
  EXPECT_EQ(m.lambda, 0.1);
  EXPECT_NE(m.software.find("blendmetric"), std::string::npos);
  ASSERT_EQ(m.weights.size(), 55);

  const double rho = spearman(m.weights, s.true_weights);
  EXPECT_GE(rho, 0.8);
  const double learned_accuracy = prediction_accuracy(m.weights, s.features, test);
  const double true_accuracy = prediction_accuracy(s.true_weights, s.features, test);
  EXPECT_GE(learned_accuracy, true_accuracy - 0.02);
  // The labels are noisy: even the true metric misses a good share of them, and the
  // uniform metric (the paper's baseline) does worse than both.
  EXPECT_LT(true_accuracy, 0.95);
  EXPECT_LT(prediction_accuracy(Eigen::VectorXd::Ones(55), s.features, test), learned_accuracy);
  std::printf(
      "recovery: spearman %.3f, test accuracy %.4f (true metric %.4f), nonzero %d, %d iterations\n",
      rho, learned_accuracy, true_accuracy, summary.nonzero, summary.iterations);
}

TEST(MetricLearning, SolutionSatisfiesKkt) {
  const auto& s = recovery_problem();
  const MetricObjective objective(s.features, s.labels, 0.1);
  Eigen::VectorXd g0;
  const Eigen::VectorXd w0 = random_interior_weights(55, 1);
  objective.evaluate(w0, &g0);
  const double scale = g0.cwiseAbs().maxCoeff();  // gradient size at a random start
  const double tol = 1e-6 * scale;

  MetricLearningSummary summary;
  const LearnedMetric m = learn_metric(s.features, s.labels, {}, &summary);
  EXPECT_TRUE(summary.converged) << summary.message;
  Eigen::VectorXd g;
  const double value = objective.evaluate(m.weights, &g);
  EXPECT_NEAR(summary.objective, value, 1e-12 * value);
  EXPECT_GE(m.weights.minCoeff(), 0.0);
  // Both kinds of condition are exercised: some weights are at the bound, some free.
  const auto at_bound = (m.weights.array() == 0).count();
  EXPECT_GT(at_bound, 0);
  EXPECT_LT(at_bound, 55);
  EXPECT_LT(kkt_violation(m.weights, g), tol) << summary.message;
  EXPECT_NEAR(summary.kkt_residual, kkt_violation(m.weights, g), 1e-12 * scale);
  // The same check rejects a non-optimal point.
  EXPECT_GT(kkt_violation(w0, g0), 1e3 * tol);
  // And no feasible nearby point is better: moving any weight a little (staying >= 0)
  // does not decrease L.
  for (int j = 0; j < 55; ++j) {
    for (double step : {-1e-4, 1e-4}) {
      Eigen::VectorXd w = m.weights;
      w[j] = std::max(0.0, w[j] + step);
      EXPECT_GE(objective.evaluate(w), value - 1e-9 * value) << "weight " << j;
    }
  }
}

TEST(MetricLearning, LargerLambdaPrunesMoreAndLargeLambdaPrunesAll) {
  const auto s = simulate_triplets(20, 30, 8, 1500, 99);
  std::vector<int> nonzero;
  for (double lambda : {0.0, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 1e3, 1e4}) {
    MetricLearningOptions o;
    o.lambda = lambda;
    MetricLearningSummary summary;
    learn_metric(s.features, s.labels, o, &summary);
    EXPECT_TRUE(summary.converged) << "lambda " << lambda << ": " << summary.message;
    nonzero.push_back(summary.nonzero);
  }
  for (size_t k = 1; k < nonzero.size(); ++k) {
    EXPECT_LE(nonzero[k], nonzero[k - 1] + 1) << "lambda step " << k;  // non-convex: allow one
  }
  EXPECT_LT(nonzero.back() + 5, nonzero.front());
  std::printf("nonzero by lambda:");
  for (int n : nonzero) std::printf(" %d", n);
  std::printf("\n");

  // With the guard, w = 0 is optimal exactly when lambda >= lambda_max, the largest
  // descent rate of the data term at 0: there every D = sqrt(eps), z = 0, sigmoid = 1/2,
  // so d(-log P_t)/dw_j = -(s_t / 4) (d_c,j - d_a,j) / sqrt(eps).
  Eigen::VectorXd descent = Eigen::VectorXd::Zero(30);
  for (const auto& t : s.labels) {
    const double sign = t.r == 1 ? 1 : -1;
    const Eigen::ArrayXd da =
        (s.features.row(t.ref) - s.features.row(t.a)).array().square().transpose();
    const Eigen::ArrayXd dc =
        (s.features.row(t.ref) - s.features.row(t.c)).array().square().transpose();
    descent += (sign / 4 * (dc - da) / std::sqrt(kDistanceEpsilon)).matrix();
  }
  const double lambda_max = descent.maxCoeff();
  ASSERT_GT(lambda_max, 0);
  MetricLearningOptions o;
  o.lambda = 1.5 * lambda_max;
  MetricLearningSummary summary;
  const LearnedMetric zero = learn_metric(s.features, s.labels, o, &summary);
  EXPECT_EQ(summary.nonzero, 0);
  EXPECT_EQ(zero.weights.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(summary.objective, static_cast<double>(s.labels.size()) * std::log(2.0), 1e-9);
  // The library's gradient at 0 agrees with the formula above, so lambda_max is the
  // threshold (below it w = 0 violates KKT; the optimum then has weights of order
  // 1 / lambda^2, far under the non-zero threshold at such lambda).
  const MetricObjective objective(s.features, s.labels, 0.0);
  Eigen::VectorXd g;
  objective.evaluate(Eigen::VectorXd::Zero(30), &g);
  EXPECT_LT((g + descent).cwiseAbs().maxCoeff(), 1e-9 * lambda_max);
}

TEST(MetricLearning, DeterministicForAFixedSeed) {
  const auto s = simulate_triplets(16, 20, 6, 800, 4);
  MetricLearningOptions o;
  o.seed = 42;
  MetricLearningSummary first, second;
  const LearnedMetric a = learn_metric(s.features, s.labels, o, &first);
  const LearnedMetric b = learn_metric(s.features, s.labels, o, &second);
  EXPECT_EQ(a.weights, b.weights);  // bitwise
  EXPECT_EQ(first.iterations, second.iterations);
  // Another seed starts elsewhere (different path) but reaches an equally good optimum.
  o.seed = 43;
  MetricLearningSummary other;
  const LearnedMetric c = learn_metric(s.features, s.labels, o, &other);
  EXPECT_NE(c.weights, a.weights);
  EXPECT_NEAR(other.objective, first.objective, 1e-6 * first.objective);
}

// The floor is added to the learned weights after the solve: the same solve as without
// it (the same objective and iterations), every weight raised by exactly its floor, and
// a floor of the wrong length or sign refused.
TEST(MetricLearning, AFloorIsAddedToTheLearnedWeightsAfterTheSolve) {
  const auto s = simulate_triplets(16, 20, 6, 800, 4);
  MetricLearningOptions o;
  MetricLearningSummary plain, floored;
  const LearnedMetric a = learn_metric(s.features, s.labels, o, &plain);
  o.floor.assign(20, 0.0);
  o.floor[3] = 2.5;
  o.floor[7] = 0.25;
  const LearnedMetric b = learn_metric(s.features, s.labels, o, &floored);
  Eigen::VectorXd expected = a.weights;
  expected[3] += 2.5;
  expected[7] += 0.25;
  EXPECT_EQ(b.weights, expected);
  EXPECT_EQ(floored.objective, plain.objective);
  EXPECT_EQ(floored.iterations, plain.iterations);
  o.floor.assign(19, 0.0);
  EXPECT_THROW(learn_metric(s.features, s.labels, o), InputError);
  o.floor.assign(20, 0.0);
  o.floor[0] = -1;
  EXPECT_THROW(learn_metric(s.features, s.labels, o), InputError);
}

// use_region_learning puts the Euclidean floor on the whole-face modes only, and groups
// a region's modes as learning_groups does.
TEST(MetricLearning, TheEuclideanFloorIsOnTheWholeFaceModesOnly) {
  const std::vector<std::string> names = {"disp_x.mean", "region.face.shape.1",
                                          "region.face.shape.2", "region.mouth.shape.1",
                                          "region.face.bend.1"};
  MetricLearningOptions o;
  use_region_learning(o, names, 8);
  EXPECT_EQ(o.floor, (std::vector<double>{0, 8, 8, 0, 0}));
  EXPECT_EQ(o.groups, learning_groups(names));
  EXPECT_EQ(o.groups[1], o.groups[2]);
}

}  // namespace
}  // namespace blendmetric
