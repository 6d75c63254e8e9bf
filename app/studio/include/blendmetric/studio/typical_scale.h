// What a distance in the Studio means: each number is shown beside its ratio to the rig's
// typical single-target distance (typical_distances: the median over the targets of the
// distance from the neutral to one target at weight 1), "0.8x a typical target". The
// medians cost a feature evaluation per target (about 1.5 s on ICT-FaceKit), so they are
// computed on a thread of their own, once per rig and metric; a frame never waits on them.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/metric/typical_distance.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric::studio {

// The measures a Studio readout shows.
enum class Measure { kEuclidean, kParametric, kPerceptual };

// The median of `measure` in `typical` (distance units of that measure).
double typical_median(const TypicalDistances& typical, Measure measure);

// `value` relative to `typical` (both in one measure's units) as the readouts print it:
// "0.8x a typical target"; empty when either is not finite or `typical` is not positive.
std::string typical_ratio_text(double value, double typical);

// `value` (4 significant digits) and, once `typical` is known, its ratio to the typical
// distance of `measure`: "0.42 (0.8x a typical target)"; "0.42" while it is computed;
// "n/a" for a value that is not finite.
std::string distance_text(double value, const std::optional<TypicalDistances>& typical,
                          Measure measure);

// The tooltip that explains the ratio for a rig of `num_targets` targets.
std::string typical_ratio_help(int num_targets);

class TypicalScale {
 public:
  // `rig` must outlive this.
  explicit TypicalScale(const Rig& rig);
  ~TypicalScale();  // cancels a computation in progress and waits for it to stop
  TypicalScale(const TypicalScale&) = delete;
  TypicalScale& operator=(const TypicalScale&) = delete;

  // Starts computing typical_distances(rig, metric, options) (`metric` adapted to the rig,
  // `options` what it is computed with); replaces any earlier request, cancelling it.
  void compute(const LearnedMetric& metric, const FeatureOptions& options);
  // The result of the newest request; none while it is being computed.
  std::optional<TypicalDistances> distances() const;
  // Blocks until the newest request is computed (tests, screenshots).
  void wait() const;

 private:
  struct Request {
    LearnedMetric metric;
    FeatureOptions options;
  };
  void worker_loop();

  const Rig& rig_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<Request> request_;
  std::optional<TypicalDistances> result_;
  bool working_ = false, stop_ = false;
  std::atomic<bool> cancel_{false};  // stops the computation in progress
  std::thread worker_;               // last: started once the rest stands
};

}  // namespace blendmetric::studio
