// A Studio frame while a slider is dragged with the perceptual distance live: blend,
// features, the three distances and the draw of the whole UI (two face views), headless
// on OSMesa's software rasteriser. Target: under 16 ms on the sample face. The *Ict
// variants open ICT-FaceKit (53 targets, 26,719 vertices; skipped when it is absent):
// a drag shows the new face within 50 ms and the perceptual readout within 100 ms, an
// orbit runs at 30 fps.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "blendmetric/studio/headless_host.h"
#include "blendmetric/studio/live_distances.h"
#include "support/test_rigs.h"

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
      rig,
      blendmetric::adapt_metric(blendmetric::default_metric(), rig, blendmetric::FeatureOptions{}));
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  int i = 0;
  for (auto _ : state) {
    w[0] = 0.5 + 0.4 * std::sin(0.1 * i++);
    benchmark::DoNotOptimize(live.update(w));
  }
}
BENCHMARK(BM_StudioDistancesWhileDragging)->Unit(benchmark::kMillisecond)->UseRealTime();

// A Studio on ICT-FaceKit as the user opens it (the folder as the rig), its first frame
// drawn and its work done; null (the benchmark skipped) when ICT is absent.
std::unique_ptr<HeadlessHost> ict_host(benchmark::State& state) {
  const std::filesystem::path path = blendmetric::testing::ict_facekit_path();
  if (path.empty()) {
    state.SkipWithError(
        "ICT-FaceKit not found (../shared/ict-facekit or $BLENDMETRIC_ICT_FACEKIT)");
    return nullptr;
  }
  StudioOptions options;
  options.rig = path.string();
  auto host = std::make_unique<HeadlessHost>(1280, 800, options);
  host->frame();
  host->frame();
  host->app().wait_for_work();
  return host;
}

// The slider an animator drags on ICT: the jaw.
int ict_slider(const blendmetric::Rig& rig) { return std::max(0, rig.target_index("jawOpen")); }

// A frame while a slider is dragged on ICT: what the user sees of the new face, with
// `overlay` shown (the field recomputed for each new face).
void drag_ict(benchmark::State& state, blendmetric::OverlayField overlay) {
  const auto hosted = ict_host(state);
  if (!hosted) return;
  HeadlessHost& host = *hosted;
  host.app().overlay().field = overlay;
  host.frame();
  host.app().wait_for_work();
  const int k = ict_slider(host.app().rig());
  int i = 0;
  for (auto _ : state) {
    host.app().editor().set(k, 0.5 + 0.4 * std::sin(0.1 * i++), false, false);
    host.frame();
  }
}
void BM_StudioFrameWhileDraggingIct(benchmark::State& state) {
  drag_ict(state, blendmetric::OverlayField::kNone);
}
BENCHMARK(BM_StudioFrameWhileDraggingIct)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_StudioFrameWhileDraggingIctSaliency(benchmark::State& state) {
  drag_ict(state, blendmetric::OverlayField::kSaliency);
}
BENCHMARK(BM_StudioFrameWhileDraggingIctSaliency)->Unit(benchmark::kMillisecond)->UseRealTime();

// A frame while the camera orbits ICT (the left button dragged over the current view):
// the weights stay, only the camera changes.
void BM_StudioOrbitIct(benchmark::State& state) {
  const auto hosted = ict_host(state);
  if (!hosted) return;
  HeadlessHost& host = *hosted;
  const auto view = host.app().widget("view:current");
  if (!view) {
    state.SkipWithError("no current view on screen");
    return;
  }
  host.mouse_move(view->cx(), view->cy());
  host.frame();
  host.mouse_button(true);
  host.frame();
  int i = 0;
  for (auto _ : state) {
    // Back and forth by 20 px, past ImGui's drag threshold from the press.
    host.mouse_move(view->cx() + (i++ % 2 == 0 ? 10.0f : -10.0f), view->cy());
    host.frame();
  }
  host.mouse_button(false);
  host.frame();
}
BENCHMARK(BM_StudioOrbitIct)->Unit(benchmark::kMillisecond)->UseRealTime();

// From a weight change on ICT until the perceptual readout shows the distance of those
// weights, the UI drawing frames meanwhile (as the window does while work is pending).
void BM_StudioReadoutLatencyIct(benchmark::State& state) {
  const auto hosted = ict_host(state);
  if (!hosted) return;
  HeadlessHost& host = *hosted;
  const int k = ict_slider(host.app().rig());
  int i = 0;
  long frames = 0;
  for (auto _ : state) {
    host.app().editor().set(k, 0.5 + 0.4 * std::sin(0.7 * i++), false, false);
    do {
      host.frame();
      ++frames;
    } while (host.app().distances().perceptual_pending);
    state.PauseTiming();
    host.app().wait_for_work();  // the sensitivities of the rest, not part of the latency
    host.frame();
    state.ResumeTiming();
  }
  state.counters["frames"] = static_cast<double>(frames) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StudioReadoutLatencyIct)->Unit(benchmark::kMillisecond)->UseRealTime();

// The distances alone on ICT, on the calling thread: blend, the features of the fields the
// shipped metric weighs, the three distances.
void BM_StudioDistancesWhileDraggingIct(benchmark::State& state) {
  const std::filesystem::path path = blendmetric::testing::ict_facekit_path();
  if (path.empty()) {
    state.SkipWithError("ICT-FaceKit not found");
    return;
  }
  const blendmetric::Rig rig = blendmetric::load_rig(path.string());
  blendmetric::studio::LiveDistances live(
      rig,
      blendmetric::adapt_metric(blendmetric::default_metric(), rig, blendmetric::FeatureOptions{}));
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  const int k = ict_slider(rig);
  int i = 0;
  for (auto _ : state) {
    w[k] = 0.5 + 0.4 * std::sin(0.1 * i++);
    benchmark::DoNotOptimize(live.update(w, false));
  }
}
BENCHMARK(BM_StudioDistancesWhileDraggingIct)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
