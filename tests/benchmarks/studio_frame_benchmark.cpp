// A Studio frame while a slider is dragged with the perceptual distance live: blend,
// features, the three distances and the draw of the whole UI (two face views), headless
// on OSMesa's software rasteriser. Target: under 16 ms on the sample face.
#include <benchmark/benchmark.h>

#include <cmath>

#include "studio/headless_host.h"
#include "studio/live_distances.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/sample_face.h"

namespace {

using blendmetric::studio::HeadlessHost;
using blendmetric::studio::StudioOptions;

void BM_StudioFrameWhileDragging(benchmark::State& state) {
  HeadlessHost host(1280, 800, StudioOptions{});
  host.frame();
  const int k = host.app().rig().target_index("happy");
  int i = 0;
  for (auto _ : state) {
    // A new slider value every frame, as a drag gives.
    host.app().editor().set(k, 0.5 + 0.4 * std::sin(0.1 * i++), false, false);
    host.frame();
  }
  state.counters["perceptual"] = host.app().distances().perceptual;
}
BENCHMARK(BM_StudioFrameWhileDragging)->Unit(benchmark::kMillisecond)->UseRealTime();

// A frame with nothing changing: the cost of the UI itself.
void BM_StudioFrameIdle(benchmark::State& state) {
  HeadlessHost host(1280, 800, StudioOptions{});
  host.frame();
  for (auto _ : state) host.frame();
}
BENCHMARK(BM_StudioFrameIdle)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same without drawing: what a frame costs on the CPU before the GPU gets it.
void BM_StudioDistancesWhileDragging(benchmark::State& state) {
  const blendmetric::Rig rig = blendmetric::make_sample_face();
  blendmetric::studio::LiveDistances live(
      rig, blendmetric::adapt_metric(blendmetric::default_metric(), rig, blendmetric::FeatureOptions{}));
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  int i = 0;
  for (auto _ : state) {
    w[0] = 0.5 + 0.4 * std::sin(0.1 * i++);
    benchmark::DoNotOptimize(live.update(w));
  }
}
BENCHMARK(BM_StudioDistancesWhileDragging)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
