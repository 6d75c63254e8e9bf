// Feature extraction per expression (blend, normals, curvature, saliency, statistics).
// Run: build/release/tests/benchmarks/blendmetric_benchmarks --benchmark_filter=Features
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

// The fastest repetition beside the median: on a shared machine other work only ever adds
// time, so the minimum is the steadier figure of what the code costs.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void run(benchmark::State& state, const Rig& rig, int threads = 1, bool regions = false) {
  FeatureOptions options;
  options.threads = threads;
  options.region_features = regions;
  FeatureExtractor fx(rig, options);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  int step = 0;
  for (auto _ : state) {
    // Vary the weights so each iteration is a new expression.
    w.setZero();
    w[step % rig.num_targets()] = 0.3 + 0.1 * (step % 5);
    ++step;
    benchmark::DoNotOptimize(fx.compute(w));
  }
  state.counters["vertices"] = rig.num_vertices();
  state.counters["landmarks"] = static_cast<double>(fx.landmarks().size());
  state.counters["threads"] = threads;
  state.counters["features"] = fx.num_features();
}

void BM_FeaturesSampleFace(benchmark::State& state) {
  static const Rig rig = make_sample_face();
  run(state, rig, static_cast<int>(state.range(0)));
}
// Arg: threads per expression; the target is for one.
BENCHMARK(BM_FeaturesSampleFace)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond);

void BM_FeaturesGrid(benchmark::State& state) {
  const Rig rig = testing::grid_rig(static_cast<int>(state.range(0)));
  run(state, rig);
}
// ~10k and ~100k vertices, the same ten expressions each (every target twice, at two
// weights): the targets cost differently, so a growth figure must compare like with like.
BENCHMARK(BM_FeaturesGrid)
    ->Arg(100)
    ->Arg(316)
    ->Iterations(10)
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond);

void BM_FeaturesSampleFaceWithRegions(benchmark::State& state) {
  static const Rig rig = make_sample_face();
  run(state, rig, 1, true);
}
// The paper's 55 and the 120 region features (FeatureOptions::region_features).
BENCHMARK(BM_FeaturesSampleFaceWithRegions)
    ->UseRealTime()
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond);

const Rig* ict_rig(benchmark::State& state) {
  const std::filesystem::path p = testing::ict_facekit_path();
  if (p.empty()) {
    state.SkipWithError("ICT-FaceKit not found: set BLENDMETRIC_ICT_FACEKIT");
    return nullptr;
  }
  static const Rig rig = load_rig(p);
  return &rig;
}

void BM_FeaturesIctFace(benchmark::State& state) {
  if (const Rig* rig = ict_rig(state)) run(state, *rig, static_cast<int>(state.range(0)));
}
// Arg: threads per expression (FeatureOptions::threads); the wall time is what counts.
BENCHMARK(BM_FeaturesIctFace)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond);

void BM_FeaturesIctFaceWithRegions(benchmark::State& state) {
  if (const Rig* rig = ict_rig(state)) run(state, *rig, 1, true);
}
BENCHMARK(BM_FeaturesIctFaceWithRegions)
    ->UseRealTime()
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace blendmetric
