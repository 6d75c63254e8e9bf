// Aggregation of ~236k responses (9,828 triplets, 20 votes, 173 workers): majority and
// Dawid-Skene. Run: blendmetric_benchmarks --benchmark_filter=Aggregate
#include <benchmark/benchmark.h>

#include <random>

#include "blendmetric/experiment/aggregation.h"
#include "support/triplet_lists.h"

namespace blendmetric {
namespace {

const std::vector<Response>& responses(const ExpressionSet& e, const testing::TripletList& l) {
  static const std::vector<Response> rs = [&] {
    const HitPlan plan = plan_hits(static_cast<int>(l.triplets.size()), {});
    const auto as = assign_workers(plan, std::vector<double>(173, 1.0), 3);
    std::vector<Response> out;
    std::mt19937 gen(1);
    for (const HitAssignment& x : as) {
      const Hit& h = plan.hits[x.hit];
      for (size_t p = 0; p < h.questions.size(); ++p) {
        const HitQuestion& q = h.questions[p];
        const Triplet& t = l.triplets[q.triplet];
        out.push_back({"worker" + std::to_string(x.worker), h.id, static_cast<int>(p) + 1,
                       l.ids[q.triplet], e.ids[t.ref], e.ids[q.swapped ? t.c : t.a],
                       e.ids[q.swapped ? t.a : t.c], gen() % 2 ? 'a' : 'c', 5000.0 + gen() % 20000,
                       q.control, false});
      }
    }
    return out;
  }();
  return rs;
}

void BM_Aggregate(benchmark::State& state) {
  const ExpressionSet e = testing::numbered_expressions(28);
  const testing::TripletList l = testing::every_triplet(28, "q");
  const auto& rs = responses(e, l);
  AggregationOptions o;
  o.method = state.range(0) == 0 ? LabelMethod::kMajority : LabelMethod::kDawidSkene;
  for (auto _ : state)
    benchmark::DoNotOptimize(aggregate_responses(rs, e, l.triplets, l.ids, {}, o));
  state.counters["responses"] = static_cast<double>(rs.size());
}
BENCHMARK(BM_Aggregate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace blendmetric
