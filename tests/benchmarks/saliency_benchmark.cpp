#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>

#include "blendmetric/geometry/saliency.h"
#include "blendmetric/geometry/topology.h"
#include "support/analytic_meshes.h"

namespace blendmetric {
namespace {

// A smooth, non-constant stand-in for mean curvature (the cost does not depend on it).
Eigen::VectorXd smooth_field(const Positions& V) {
  Eigen::VectorXd c(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    c[i] = 1 + 0.5 * std::sin(3 * V(i, 0)) * std::cos(2 * V(i, 1)) + 0.3 * V(i, 2);
  }
  return c;
}

void run(benchmark::State& state, const Mesh& m, const SaliencyOptions& options) {
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  const Eigen::VectorXd c = smooth_field(m.vertices);
  SaliencyWorkspace ws;
  Eigen::VectorXd s;
  for (auto _ : state) {
    mesh_saliency(m.vertices, topo, c, options, s, &ws);
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["vertices"] = m.num_vertices();
  state.counters["exact_sigmas"] = ws.num_exact;  // of the 8 distinct: the rest by cells
  state.SetItemsProcessed(state.iterations() * m.num_vertices());
}

// Default options: epsilon = 0.3% of the bounding-box diagonal, so the neighbours per
// vertex grow with mesh density (~1.6% of a sphere's vertices lie within 24 epsilon); the
// sigmas whose balls hold over max_exact_neighbours (256) vertices on average are averaged
// by cells, so the time per vertex stays roughly constant. Levels 4-7: 2,562 / 10,242 /
// 40,962 / 163,842 vertices.
void BM_SaliencyIcosphere(benchmark::State& state) {
  run(state, testing::icosphere(1.0, static_cast<int>(state.range(0))), SaliencyOptions{});
}
BENCHMARK(BM_SaliencyIcosphere)->Arg(4)->Arg(5)->Arg(6)->Arg(7)->Unit(benchmark::kMillisecond);

// A face-like open sheet: n x n bump plane (2,500 / 10,000 / 40,000 / 99,856 vertices).
void plane_sizes(benchmark::internal::Benchmark* b) {
  for (const int n : {50, 100, 200, 316}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

void BM_SaliencyBumpPlane(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  run(state, testing::bump_plane(1.0, n, 0.3, 0.25), SaliencyOptions{});
}
BENCHMARK(BM_SaliencyBumpPlane)->Apply(plane_sizes);

// The exact path everywhere (max_exact_neighbours = infinity), for comparison: the pairs
// per vertex grow with N, so the time grows ~N^2 (99,856 vertices take seconds).
void BM_SaliencyBumpPlaneExact(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SaliencyOptions options;
  options.max_exact_neighbours = std::numeric_limits<double>::infinity();
  run(state, testing::bump_plane(1.0, n, 0.3, 0.25), options);
}
BENCHMARK(BM_SaliencyBumpPlaneExact)->Apply(plane_sizes);

// Fixed neighbours per vertex: epsilon shrinks with the edge length (halves per level), so
// this measures the scaling in N at constant neighbourhood size (~40 vertices per ball).
void BM_SaliencyIcosphereFixedNeighbours(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  const Mesh m = testing::icosphere(1.0, level);
  SaliencyOptions options;
  options.epsilon = saliency_epsilon(m.vertices) / std::pow(2.0, level - 4);
  run(state, m, options);
}
BENCHMARK(BM_SaliencyIcosphereFixedNeighbours)
    ->Arg(4)
    ->Arg(5)
    ->Arg(6)
    ->Arg(7)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace blendmetric
