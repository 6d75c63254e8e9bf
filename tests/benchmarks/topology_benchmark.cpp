#include <benchmark/benchmark.h>

#include "blendmetric/geometry/topology.h"
#include "support/analytic_meshes.h"

namespace blendmetric {

static void BM_BuildTopology(benchmark::State& state) {
  const Mesh m = testing::icosphere(1.0, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(build_topology(m.triangles, m.num_vertices()));
  state.counters["vertices"] = m.num_vertices();
}
BENCHMARK(BM_BuildTopology)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace blendmetric
