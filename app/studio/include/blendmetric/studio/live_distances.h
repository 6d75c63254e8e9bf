// The distances the Studio shows while a slider moves: from the current face to the
// reference, by the Euclidean baseline, the parametric baseline and the perceptual
// metric, plus each slider's sensitivity (how much the perceptual distance changes per
// unit of that weight), computed on a worker thread so dragging stays smooth. On a large
// rig the perceptual distance is computed on the worker too (ICT-FaceKit's features take
// ~4 ms a face), so a frame never waits on it.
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
  // True while `perceptual` is still that of earlier weights (or reference): the distance
  // of these is being computed on the worker.
  bool perceptual_pending = false;
};

// Where update() computes the perceptual distance: on the calling thread, on the worker,
// or (kAuto) on the worker when the rig has more than kPerceptualOnWorkerVertices
// vertices. The sample face (3,807 vertices) takes 0.2 ms a face, ICT-FaceKit (26,719)
// ~4 ms: the rule is by size, not timing, so the same rig always behaves the same.
enum class PerceptualThread { kAuto, kCaller, kWorker };
inline constexpr int kPerceptualOnWorkerVertices = 10000;

class LiveDistances {
 public:
  // `metric` must already be adapted to `rig` (adapt_metric). The rig must outlive this.
  LiveDistances(const Rig& rig, LearnedMetric metric, const FeatureOptions& options = {},
                PerceptualThread where = PerceptualThread::kAuto);
  ~LiveDistances();
  LiveDistances(const LiveDistances&) = delete;
  LiveDistances& operator=(const LiveDistances&) = delete;

  // The reference: an expression of the rig, or a face of its topology (no weights).
  void set_reference(const Eigen::VectorXd& weights);
  void set_reference_positions(const Positions& positions);
  const Positions& reference_positions() const { return reference_positions_; }
  // The face of the last update()'s weights (num_vertices x 3).
  const Positions& current_positions() const { return current_positions_; }

  // Distances from the blend of `weights` to the reference. The Euclidean and parametric
  // ones on the calling thread; the perceptual one there too, or, when it runs on the
  // worker (perceptual_on_worker()), the newest finished value with perceptual_pending
  // set until the worker has the distance of these weights (readout() then has it; the
  // newest request replaces an unfinished one). With `with_sensitivities` also asks the
  // worker for the sensitivities at `weights`; the Studio asks only once a drag pauses,
  // so the worker does not compete with it. A perceptual request drops unfinished
  // sensitivities (they are of weights that moved on): ask again once the weights rest.
  DistanceReadout update(const Eigen::VectorXd& weights, bool with_sensitivities = true);
  void request_sensitivities(const Eigen::VectorXd& weights);
  // The readout of the last update(), with the newest perceptual distance the worker
  // finished since (perceptual_pending false once it is that of the last update()).
  DistanceReadout readout() const;
  bool perceptual_on_worker() const { return perceptual_on_worker_; }

  // d(perceptual)/d(w_k) by a one-sided difference of step 0.02 into [0, 1], for the
  // last weights whose computation finished; NaN where not yet computed, and all NaN
  // from a change of reference until they are computed against the new one.
  std::vector<double> sensitivities() const;
  // True while the worker has work (a perceptual distance or sensitivities).
  bool busy() const { return busy_; }
  // Blocks until the worker has finished the newest requests (tests, screenshots).
  void wait_idle() const;

  const LearnedMetric& metric() const { return metric_; }
  // The feature options in use: only the fields the metric weighs.
  const FeatureOptions& feature_options() const { return options_; }

 private:
  double perceptual(FeatureExtractor& fx, const Eigen::VectorXd& w,
                    const Eigen::VectorXd& reference) const;
  void worker_loop();
  void forget_sensitivities();  // with mutex_ held
  // Worker steps, entered and left with `lock` held.
  void compute_perceptual(FeatureExtractor& fx, std::unique_lock<std::mutex>& lock);
  void compute_sensitivities(FeatureExtractor& fx, std::unique_lock<std::mutex>& lock);

  const Rig& rig_;
  LearnedMetric metric_;
  FeatureOptions options_;
  VertexDistance vertex_distance_;
  FeatureExtractor extractor_;  // main thread
  Eigen::VectorXd reference_weights_;
  bool reference_has_weights_ = true;
  Positions reference_positions_, current_positions_;
  Eigen::VectorXd reference_input_;  // metric input of the reference
  bool perceptual_on_worker_;

  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<Eigen::VectorXd> request_;             // sensitivities
  std::optional<Eigen::VectorXd> perceptual_request_;  // the perceptual distance
  std::uint64_t perceptual_version_ = 0;               // of the newest perceptual request
  DistanceReadout readout_;
  std::vector<double> sensitivities_;
  std::uint64_t reference_epoch_ = 0;  // counts reference changes
  std::atomic<bool> busy_{false}, stop_{false};
  std::thread worker_;
};

}  // namespace blendmetric::studio
