// Metric learning (Eq. 4) at the paper's size: 2,905 triplets of 28 expressions with 55
// features (the paper: about 22 s in Matlab). Labels are simulated from a sparse true
// metric with the logistic model of Eq. 5.
// Run: build/release/tests/benchmarks/blendmetric_benchmarks --benchmark_filter=Learn
#include <benchmark/benchmark.h>

#include "blendmetric/metric/metric_learning.h"
#include "support/simulated_triplets.h"

namespace blendmetric {
namespace {

void BM_LearnMetricPaperSize(benchmark::State& state) {
  static const auto s = testing::simulate_triplets(28, 55, 19, 2905, 2023);
  MetricLearningSummary summary;
  for (auto _ : state) benchmark::DoNotOptimize(learn_metric(s.features, s.labels, {}, &summary));
  state.counters["triplets"] = static_cast<double>(s.labels.size());
  state.counters["iterations"] = summary.iterations;
  state.counters["nonzero"] = summary.nonzero;
  state.counters["converged"] = summary.converged ? 1 : 0;
}
BENCHMARK(BM_LearnMetricPaperSize)->Unit(benchmark::kMillisecond);

void BM_MetricObjectiveGradient(benchmark::State& state) {
  static const auto s = testing::simulate_triplets(28, 55, 19, 2905, 2023);
  const MetricObjective objective(s.features, s.labels, 0.1);
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(55, 0.5);
  Eigen::VectorXd g;
  for (auto _ : state) benchmark::DoNotOptimize(objective.evaluate(w, &g));
  state.counters["pairs"] = objective.num_pairs();
}
BENCHMARK(BM_MetricObjectiveGradient)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace blendmetric
