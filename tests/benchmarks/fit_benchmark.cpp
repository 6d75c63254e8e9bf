// The fitting assistant: geometric start + perceptual fit (Eq. 8) of one reference.
// Targets: the 5-target sample face <= 0.5 s; 50 targets of ~10k vertices <= 5 s;
// ICT-FaceKit with its 53 targets <= 2 s.
// Run: build/release/tests/benchmarks/blendmetric_benchmarks --benchmark_filter=Fit
// The metric is adapted to the rig once, outside the timing (adapt_metric: 2n+1
// feature evaluations, as the CLI and the Studio do once per rig and metric).
#include <benchmark/benchmark.h>

#include "blendmetric/assistant/expression_pruning.h"
#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/assistant/perceptual_fit.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

// A metric on every feature, the paper's 55 and the region features (W = 1, ranges by
// the rig's span), so curvature and saliency are differenced too.
LearnedMetric all_features() {
  LearnedMetric m;
  m.feature_names = all_feature_names();
  m.weights = Eigen::VectorXd::Ones(kNumAllFeatures);
  m.ranges = {all_feature_names(), Eigen::VectorXd::Zero(kNumAllFeatures),
              Eigen::VectorXd::Ones(kNumAllFeatures), FeatureScaling::kRigSpan};
  return m;
}

void run(benchmark::State& state, const Rig& rig, const Eigen::VectorXd& truth,
         const LearnedMetric& stored, bool off_span = false, int threads = 1) {
  const LearnedMetric metric = adapt_metric(stored, rig, {});
  FeatureOptions features;
  features.threads = threads;
  const FitReference ref = reference_from_positions(
      rig, off_span ? testing::off_span_blend(rig, truth) : blend(rig, truth),
      metric_feature_options(metric, {}), "reference");
  PerceptualFitSummary fit;
  for (auto _ : state) {
    PerceptualFitOptions o;
    o.geometric_start = fit_geometric(rig, ref.positions).weights;
    fit = fit_perceptual(rig, ref, metric, features, o);
    benchmark::DoNotOptimize(fit.weights.data());
  }
  state.counters["distance"] = fit.distance;
  state.counters["iterations"] = fit.iterations;
  state.counters["evaluations"] = fit.evaluations;
  state.counters["max_weight_error"] = (fit.weights - truth).cwiseAbs().maxCoeff();
}

Eigen::VectorXd sample_truth() {
  Eigen::VectorXd w(5);
  w << 0.3, 0.1, 0, 0.25, 0.05;
  return w;
}

Eigen::VectorXd grid_truth(int n) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; k += 7) w[k] = 0.05 + 0.01 * (k % 5);
  return w;
}

void BM_FitSampleFace(benchmark::State& state) {
  static const Rig rig = make_sample_face();
  run(state, rig, sample_truth(), default_metric());
}
BENCHMARK(BM_FitSampleFace)->Unit(benchmark::kMillisecond);

void BM_FitSampleFaceAllFeatures(benchmark::State& state) {
  static const Rig rig = make_sample_face();
  run(state, rig, sample_truth(), all_features());
}
BENCHMARK(BM_FitSampleFaceAllFeatures)->Unit(benchmark::kMillisecond);

// A reference the rig reproduces is answered by its geometric start (no solver runs);
// these give the solver work: the same two metrics on a reference no weights reproduce
// (testing::off_span_blend, displacements grown by up to 40% across the face).
void BM_FitSampleFaceOffSpan(benchmark::State& state) {
  static const Rig rig = make_sample_face();
  run(state, rig, sample_truth(), default_metric(), true);
}
BENCHMARK(BM_FitSampleFaceOffSpan)->Unit(benchmark::kMillisecond);

// Argument: threads (FeatureOptions::threads); `fit` and the Studio use all cores.
void BM_FitSampleFaceAllFeaturesOffSpan(benchmark::State& state) {
  static const Rig rig = make_sample_face();
  run(state, rig, sample_truth(), all_features(), true, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_FitSampleFaceAllFeaturesOffSpan)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_FitGrid50Targets(benchmark::State& state) {
  static const Rig rig = testing::many_target_grid_rig(100, 50);  // 10,000 vertices
  run(state, rig, grid_truth(50), default_metric());
}
BENCHMARK(BM_FitGrid50Targets)->Unit(benchmark::kMillisecond)->Iterations(2);

// ICT-FaceKit, all 53 targets: the Studio's case (jawOpen 0.4, both smiles 0.6, both
// browInnerUp 0.3). Target <= 2 s.
void run_ict(benchmark::State& state, bool off_span, bool all = false, int threads = 1) {
  const std::filesystem::path p = testing::ict_facekit_path();
  if (p.empty()) {
    state.SkipWithError("ICT-FaceKit not found: set BLENDMETRIC_ICT_FACEKIT");
    return;
  }
  static const Rig rig = load_rig(p);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(rig.num_targets());
  for (const char* t : {"mouthSmile_L", "mouthSmile_R"}) truth[rig.target_index(t)] = 0.6;
  for (const char* t : {"browInnerUp_L", "browInnerUp_R"}) truth[rig.target_index(t)] = 0.3;
  truth[rig.target_index("jawOpen")] = 0.4;
  run(state, rig, truth, all ? all_features() : default_metric(), off_span, threads);
}
void BM_FitIct53Targets(benchmark::State& state) { run_ict(state, false); }
BENCHMARK(BM_FitIct53Targets)->Unit(benchmark::kMillisecond)->Iterations(3);
void BM_FitIct53TargetsOffSpan(benchmark::State& state) { run_ict(state, true); }
BENCHMARK(BM_FitIct53TargetsOffSpan)->Unit(benchmark::kMillisecond)->Iterations(3);
// The same two with a metric on all 259 features (curvature and saliency differenced);
// argument: threads.
void BM_FitIct53TargetsAllFeatures(benchmark::State& state) {
  run_ict(state, false, true, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_FitIct53TargetsAllFeatures)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
void BM_FitIct53TargetsAllFeaturesOffSpan(benchmark::State& state) {
  run_ict(state, true, true, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_FitIct53TargetsAllFeaturesOffSpan)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

// Pruning a library: the default metric's distance matrix over M random sample-face
// mixes and the greedy set cover at threshold 0 (every distinct face kept, the worst
// case of the cover). Target: a 10,000-expression library in seconds.
void BM_PruneSampleFaceLibrary(benchmark::State& state) {
  static const Rig rig = make_sample_face();
  const int m = static_cast<int>(state.range(0));
  Eigen::MatrixXd w =
      (Eigen::MatrixXd::Random(m, rig.num_targets()).array() + 1.0) / (2.0 * rig.num_targets());
  size_t kept = 0;
  for (auto _ : state) {
    const Eigen::MatrixXd d = distance_matrix(rig, w, "default", {});
    kept = prune_by_threshold(d, 0.0).kept.size();
  }
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_PruneSampleFaceLibrary)
    ->Arg(1000)
    ->Arg(10000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace blendmetric
