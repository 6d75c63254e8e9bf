// The distances the Studio shows while a slider moves: from the current face to the
// reference, by the Euclidean baseline, the parametric baseline and the perceptual
// metric, plus each slider's sensitivity (how much the perceptual distance changes per
// unit of that weight), computed on a worker thread so dragging stays smooth.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/metric/vertex_distance.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric::studio {

struct DistanceReadout {
  double euclidean = 0;   // mean vertex distance, unit-box units
  double parametric = 0;  // |w - w_ref|; NaN when the reference has no weights (a file)
  double perceptual = 0;  // Eq. 6 with the loaded metric
};

class LiveDistances {
 public:
  // `metric` must already be adapted to `rig` (adapt_metric). The rig must outlive this.
  LiveDistances(const Rig& rig, LearnedMetric metric, const FeatureOptions& options = {});
  ~LiveDistances();
  LiveDistances(const LiveDistances&) = delete;
  LiveDistances& operator=(const LiveDistances&) = delete;

  // The reference: an expression of the rig, or a face of its topology (no weights).
  void set_reference(const Eigen::VectorXd& weights);
  void set_reference_positions(const Positions& positions);
  const Positions& reference_positions() const { return reference_positions_; }
  // The face of the last update()'s weights (num_vertices x 3).
  const Positions& current_positions() const { return current_positions_; }

  // Distances from the blend of `weights` to the reference, on the calling thread
  // (features of one face and three distances). With `with_sensitivities` also asks the
  // worker for the sensitivities at `weights` (the newest request replaces an unfinished
  // one); the Studio asks only once a drag pauses, so the worker does not compete with it.
  DistanceReadout update(const Eigen::VectorXd& weights, bool with_sensitivities = true);
  void request_sensitivities(const Eigen::VectorXd& weights);

  // d(perceptual)/d(w_k) by a one-sided difference of step 0.02 into [0, 1], for the
  // last weights whose computation finished; NaN where not yet computed, and all NaN
  // from a change of reference until they are computed against the new one.
  std::vector<double> sensitivities() const;
  // True while the worker is computing.
  bool busy() const { return busy_; }
  // Blocks until the worker has finished the newest request (tests, screenshots).
  void wait_idle() const;

  const LearnedMetric& metric() const { return metric_; }
  // The feature options in use: only the fields the metric weighs.
  const FeatureOptions& feature_options() const { return options_; }

 private:
  double perceptual(FeatureExtractor& fx, const Eigen::VectorXd& w, const Eigen::VectorXd& reference) const;
  void worker_loop();
  void forget_sensitivities();  // with mutex_ held

  const Rig& rig_;
  LearnedMetric metric_;
  FeatureOptions options_;
  VertexDistance vertex_distance_;
  FeatureExtractor extractor_;  // main thread
  Eigen::VectorXd reference_weights_;
  bool reference_has_weights_ = true;
  Positions reference_positions_, current_positions_;
  Eigen::VectorXd reference_input_;  // metric input of the reference

  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<Eigen::VectorXd> request_;
  std::vector<double> sensitivities_;
  std::uint64_t reference_epoch_ = 0;  // counts reference changes
  std::atomic<bool> busy_{false}, stop_{false};
  std::thread worker_;
};

}  // namespace blendmetric::studio
