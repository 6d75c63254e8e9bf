#include "blendmetric/study/study_simulation.h"

#include <algorithm>
#include <cmath>

#include "../experiment/seeded_random.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/study/adaptive_selection.h"

namespace blendmetric {

const char* to_string(AllocationStrategy s) {
  return s == AllocationStrategy::kRandom ? "random" : "adaptive";
}

namespace {

// One run of one strategy: test accuracy at each checkpoint.
std::vector<double> run_once(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& f,
                             const PerceptionModel& model, const std::vector<Triplet>& pool,
                             const std::vector<LabeledTriplet>& test, AllocationStrategy strategy,
                             const StudySimulationOptions& o, long budget, std::uint64_t seed) {
  detail::SeededRandom rng(seed);
  SimulatedPanel panel(model, o.observers, o.observer, rng.derive(1));
  const size_t n = pool.size();
  std::vector<int> votes(n, 0), votes_a(n, 0), votes_c(n, 0);
  std::vector<std::vector<char>> seen(static_cast<size_t>(o.observers), std::vector<char>(n, 0));
  std::vector<double> priority(n, 0.0), uncertainty(n, 1.0);
  auto w = [&](int i) -> Eigen::VectorXd { return weights.row(i).transpose(); };
  std::vector<double> curve;
  long done = 0, next_checkpoint = o.checkpoint_every;
  TripletPick pick{o.per_hit, o.max_votes};
  const int floor_votes = strategy == AllocationStrategy::kAdaptive ? o.initial_votes : o.max_votes;
  int stuck = 0;
  while (done < budget) {
    const int worker = rng.index(o.observers);
    if (strategy == AllocationStrategy::kRandom) {
      for (double& p : priority) p = rng.uniform();
    } else {
      for (size_t t = 0; t < n; ++t) priority[t] = uncertainty[t] + 1e-9 * rng.uniform();
    }
    const std::vector<int> hit =
        pick_triplets(priority, votes, seen[static_cast<size_t>(worker)], floor_votes, pick);
    if (hit.empty()) {
      if (++stuck > 10 * o.observers) break;  // every triplet at max_votes or seen by all
      continue;
    }
    stuck = 0;
    for (int t : hit) {
      const Triplet& tr = pool[static_cast<size_t>(t)];
      const bool swapped = rng.bernoulli(0.5);
      const int a = swapped ? tr.c : tr.a, c = swapped ? tr.a : tr.c;
      const char ch = panel.answer(worker, w(tr.ref), w(a), w(c));
      const bool canonical_a = (ch == 'a') != swapped;
      ++(canonical_a ? votes_a : votes_c)[static_cast<size_t>(t)];
      ++votes[static_cast<size_t>(t)];
      seen[static_cast<size_t>(worker)][static_cast<size_t>(t)] = 1;
      if (++done >= next_checkpoint || done >= budget) {
        const std::vector<LabeledTriplet> labels = majority_labels(pool, votes_a, votes_c);
        double acc = 0.5;
        if (!labels.empty()) {
          const LearnedMetric m = learn_metric(f, labels, o.learning);
          acc = prediction_accuracy(m.weights, f, test);
          if (strategy == AllocationStrategy::kAdaptive)
            uncertainty = triplet_uncertainty(m.weights, f, pool);
        }
        curve.push_back(acc);
        next_checkpoint += o.checkpoint_every;
        if (done >= budget) break;
      }
    }
  }
  return curve;
}

}  // namespace

StudySimulationResult simulate_study(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& f,
                                     const PerceptionModel& model,
                                     const std::vector<Triplet>& triplets,
                                     const std::vector<AllocationStrategy>& strategies,
                                     const StudySimulationOptions& options,
                                     const RunControl& control) {
  StudySimulationOptions o = options;
  if (weights.rows() != f.rows())
    throw InputError("simulate-study: weights and features differ in rows");
  if (!(o.test_share > 0 && o.test_share < 1))
    throw InputError("simulate-study: test share must be in (0, 1)");
  if (o.repeats < 1) throw InputError("simulate-study: repeats must be at least 1");
  if (o.per_hit < 1) throw InputError("simulate-study: per_hit must be at least 1");
  if (o.initial_votes < 0 || o.max_votes < 1) throw InputError("simulate-study: bad vote limits");
  const int n = static_cast<int>(triplets.size());
  const int test_n = static_cast<int>(std::lround(o.test_share * n));
  if (n - test_n < o.per_hit || test_n < 1) {
    throw InputError("simulate-study: " + std::to_string(n) +
                     " triplets are too few for a pool and a test set");
  }
  if (o.budget <= 0) o.budget = 5L * (n - test_n);
  if (o.checkpoint_every <= 0)
    o.checkpoint_every = static_cast<int>(std::max<long>(1, o.budget / 20));
  if (o.budget < o.per_hit) throw InputError("simulate-study: the budget is below one HIT");
  StudySimulationResult result;
  result.pool_triplets = n - test_n;
  result.test_triplets = test_n;
  result.budget = o.budget;
  std::vector<std::vector<std::vector<double>>> runs(strategies.size());
  const int total = o.repeats * static_cast<int>(strategies.size());
  int finished = 0;
  for (int r = 0; r < o.repeats; ++r) {
    const Split split = random_split(n, 1.0 - o.test_share, o.seed + static_cast<unsigned long>(r));
    std::vector<Triplet> pool;
    for (int i : split.train) pool.push_back(triplets[static_cast<size_t>(i)]);
    std::vector<LabeledTriplet> test;
    for (int i : split.test) {
      const Triplet& t = triplets[static_cast<size_t>(i)];
      const char ch = model_choice(model, weights.row(t.ref).transpose(),
                                   weights.row(t.a).transpose(), weights.row(t.c).transpose());
      if (ch != 0) test.push_back({t.ref, t.a, t.c, ch == 'a' ? 1 : 0, 0, 0});
    }
    for (size_t s = 0; s < strategies.size(); ++s) {
      // The same seed for both strategies: the same split, panel and first draws.
      runs[s].push_back(
          run_once(weights, f, model, pool, test, strategies[s], o, o.budget, o.seed * 7919 + r));
      if (control.cancelled()) throw Cancelled("simulate study");
      control.report("simulate", static_cast<double>(++finished) / total);
    }
  }
  for (size_t s = 0; s < strategies.size(); ++s) {
    StudySimulationCurve c;
    c.strategy = strategies[s];
    size_t points = runs[s][0].size();
    for (const auto& run : runs[s]) points = std::min(points, run.size());
    for (size_t k = 0; k < points; ++k) {
      c.judgments.push_back(
          std::min<long>(o.budget, static_cast<long>(k + 1) * o.checkpoint_every));
      std::vector<double> v;
      for (const auto& run : runs[s]) v.push_back(run[k]);
      c.accuracy.push_back(mean_interval95(v));
    }
    result.curves.push_back(std::move(c));
  }
  return result;
}

}  // namespace blendmetric
