// `simulate-study`: measures what adaptive vote allocation saves, with SIMULATED
// observers (simulated_observers.h; not people). The triplets are split (seeded) into a
// training pool and a test set; the test labels are the noiseless perception model's
// answers (what the simulated observers would agree on without noise). Simulated
// workers then answer HITs of `per_hit` triplets from the pool, one HIT at a time,
// each chosen by pick_triplets — by a fresh random priority (random, balanced: fewest
// votes first) or, once every triplet has `initial_votes`, by the current metric's
// uncertainty (adaptive). Every `checkpoint_every` judgments the metric is re-fit on the
// majority labels so far (that fit also steers the adaptive strategy) and its accuracy
// on the test set recorded. Judgments count the votes (original questions); controls
// and qualification, the same for both strategies, are left out.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "blendmetric/evaluation/prediction_accuracy.h"
#include "blendmetric/experiment/simulated_observers.h"
#include "blendmetric/experiment/triplets.h"
#include "blendmetric/metric/metric_learning.h"
#include "blendmetric/run/run_control.h"

namespace blendmetric {

enum class AllocationStrategy { kRandom, kAdaptive };
const char* to_string(AllocationStrategy s);

struct StudySimulationOptions {
  std::uint64_t seed = 1;
  int repeats = 5;  // independent runs (seed, seed + 1, ...) averaged
  double test_share = 0.3;
  long budget = 0;           // judgments; 0: 5 per pool triplet
  int checkpoint_every = 0;  // judgments; 0: budget / 20
  int per_hit = 10;          // votes per HIT
  int initial_votes = 1;     // adaptive: balanced votes before uncertainty steers
  int max_votes = 20;
  int observers = 173;
  ObserverModelOptions observer;
  MetricLearningOptions learning;
};

struct StudySimulationCurve {
  AllocationStrategy strategy = AllocationStrategy::kRandom;
  std::vector<long> judgments;     // at each checkpoint
  std::vector<Interval> accuracy;  // test accuracy over repeats (mean, 95%)
};

struct StudySimulationResult {
  std::vector<StudySimulationCurve> curves;  // one per strategy asked for
  int pool_triplets = 0, test_triplets = 0;
  long budget = 0;
};

// Inputs:
//   weights             M x n blend weights (what the simulated observers see)
//   normalized_features M x F features the metric is learned on (normalized_features)
//   model               the simulated observers' perception model
//   triplets            all triplets (canonical orientation)
//   strategies          which to run
// Throws InputError on options that do not fit (no pool, budget below one HIT, ...), and
// Cancelled when control.cancel is set. Progress is stage "simulate".
StudySimulationResult simulate_study(const Eigen::MatrixXd& weights,
                                     const Eigen::MatrixXd& normalized_features,
                                     const PerceptionModel& model,
                                     const std::vector<Triplet>& triplets,
                                     const std::vector<AllocationStrategy>& strategies,
                                     const StudySimulationOptions& options,
                                     const RunControl& control = {});

}  // namespace blendmetric
