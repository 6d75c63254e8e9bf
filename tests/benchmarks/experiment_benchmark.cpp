// The whole `blendmetric experiment` on the sample face (target: at most 30 s).
// Run: build/release/tests/benchmarks/blendmetric_benchmarks --benchmark_filter=Experiment
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "blendmetric/evaluation/experiment_pipeline.h"
#include "blendmetric/rig/sample_face.h"

namespace blendmetric {
namespace {

void BM_ExperimentSampleFace(benchmark::State& state) {
  const Rig rig = make_sample_face();
  const auto dir =
      std::filesystem::temp_directory_path() / ("bm-experiment-" + std::to_string(::getpid()));
  for (auto _ : state) {
    const ExperimentSummary s = run_experiment(rig, ExperimentOptions{}, dir);
    benchmark::DoNotOptimize(s.labels);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ExperimentSampleFace)->Unit(benchmark::kSecond)->Iterations(2);

}  // namespace
}  // namespace blendmetric
