#include <benchmark/benchmark.h>

#include "blendmetric/geometry/curvature.h"
#include "support/analytic_meshes.h"

namespace blendmetric {

// The per-expression hot path: fixed connectivity, a reused workspace and output, default
// radius (2.3 mean edge lengths). Icosphere levels 4, 5, 6: 2,562, 10,242 and 40,962
// vertices; the time per vertex should stay flat (O(N x ball size)).
static void BM_NormalCycleCurvature(benchmark::State& state) {
  const Mesh m = testing::icosphere(1.0, static_cast<int>(state.range(0)));
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const CurvatureOptions options;
  CurvatureWorkspace workspace;
  CurvatureField field;
  for (auto _ : state) {
    normal_cycle_curvature(m.vertices, m.triangles, topo, options, field, workspace);
    benchmark::DoNotOptimize(field.k_min.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = m.num_vertices();
  state.counters["per_vertex"] =
      benchmark::Counter(m.num_vertices(), benchmark::Counter::kIsIterationInvariantRate |
                                               benchmark::Counter::kInvert);
}
BENCHMARK(BM_NormalCycleCurvature)->Arg(4)->Arg(5)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace blendmetric
