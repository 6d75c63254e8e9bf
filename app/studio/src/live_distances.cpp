#include "blendmetric/studio/live_distances.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "blendmetric/metric/expression_metric.h"

namespace blendmetric::studio {

namespace {

// Only the fields the metric weighs are computed (the shipped metric weighs displacement
// and normals only): the other features are 0 and have weight 0, so distances are the
// same, at a fraction of the cost.
FeatureOptions weighed_fields(const LearnedMetric& metric, const FeatureOptions& options) {
  return metric_feature_options(metric, options);
}

}  // namespace

LiveDistances::LiveDistances(const Rig& rig, LearnedMetric metric, const FeatureOptions& options,
                             PerceptualThread where)
    : rig_(rig),
      metric_(std::move(metric)),
      options_(weighed_fields(metric_, options)),
      vertex_distance_(rig),
      extractor_(rig, options_),
      perceptual_on_worker_(
          where == PerceptualThread::kWorker ||
          (where == PerceptualThread::kAuto && rig.num_vertices() > kPerceptualOnWorkerVertices)),
      sensitivities_(static_cast<size_t>(rig.num_targets()),
                     std::numeric_limits<double>::quiet_NaN()) {
  check_metric_matches(metric_, rig, "metric");
  set_reference(Eigen::VectorXd::Zero(rig.num_targets()));
  worker_ = std::thread([this] { worker_loop(); });
}

LiveDistances::~LiveDistances() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void LiveDistances::set_reference(const Eigen::VectorXd& weights) {
  std::lock_guard<std::mutex> lock(mutex_);
  reference_weights_ = weights;
  reference_has_weights_ = true;
  reference_positions_ = blend(rig_, weights);
  reference_input_ = metric_input(metric_, extractor_.compute(weights), weights, rig_, "metric");
  forget_sensitivities();
}

void LiveDistances::set_reference_positions(const Positions& positions) {
  std::lock_guard<std::mutex> lock(mutex_);
  reference_has_weights_ = false;
  reference_positions_ = positions;
  reference_weights_ = Eigen::VectorXd::Zero(rig_.num_targets());
  reference_input_ = metric_input(metric_, extractor_.compute_positions(positions),
                                  reference_weights_, rig_, "metric");
  forget_sensitivities();
}

void LiveDistances::forget_sensitivities() {
  sensitivities_.assign(sensitivities_.size(), std::numeric_limits<double>::quiet_NaN());
  ++reference_epoch_;     // sensitivities the worker is computing now are against the old reference
  ++perceptual_version_;  // and so is a distance it is computing
}

double LiveDistances::perceptual(FeatureExtractor& fx, const Eigen::VectorXd& w,
                                 const Eigen::VectorXd& reference) const {
  return metric_.distance(metric_input(metric_, fx.compute(w), w, rig_, "metric"), reference);
}

DistanceReadout LiveDistances::update(const Eigen::VectorXd& weights, bool with_sensitivities) {
  DistanceReadout r;
  blend(rig_, weights, current_positions_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    r.euclidean = vertex_distance_.between(current_positions_, reference_positions_);
    r.parametric = reference_has_weights_ ? (weights - reference_weights_).norm()
                                          : std::numeric_limits<double>::quiet_NaN();
    if (perceptual_on_worker_) {
      r.perceptual = readout_.perceptual;  // the newest finished, until the worker has these
      r.perceptual_pending = true;
      perceptual_request_ = weights;
      ++perceptual_version_;
      busy_ = true;
    } else {
      r.perceptual = perceptual(extractor_, weights, reference_input_);
    }
    readout_ = r;
  }
  if (perceptual_on_worker_) cv_.notify_all();
  if (with_sensitivities) request_sensitivities(weights);
  return r;
}

DistanceReadout LiveDistances::readout() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return readout_;
}

void LiveDistances::request_sensitivities(const Eigen::VectorXd& weights) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    request_ = weights;
    busy_ = true;
  }
  cv_.notify_all();
}

std::vector<double> LiveDistances::sensitivities() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sensitivities_;
}

void LiveDistances::wait_idle() const {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !busy_ && !request_ && !perceptual_request_; });
}

void LiveDistances::worker_loop() {
  FeatureExtractor fx(rig_, options_);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait(lock,
             [this] { return stop_ || request_.has_value() || perceptual_request_.has_value(); });
    if (stop_) return;
    // The readout first: it is what a drag shows; sensitivities wait for the weights to rest.
    if (perceptual_request_) {
      compute_perceptual(fx, lock);
    } else {
      compute_sensitivities(fx, lock);
    }
    busy_ = request_.has_value() || perceptual_request_.has_value();
    cv_.notify_all();
  }
}

void LiveDistances::compute_perceptual(FeatureExtractor& fx, std::unique_lock<std::mutex>& lock) {
  const Eigen::VectorXd w = *perceptual_request_;
  const Eigen::VectorXd reference = reference_input_;
  const std::uint64_t version = perceptual_version_;
  perceptual_request_.reset();
  lock.unlock();  // the main thread keeps updating while this runs
  const double d = perceptual(fx, w, reference);
  lock.lock();
  readout_.perceptual = d;  // the newest finished value, shown even when superseded
  readout_.perceptual_pending = version != perceptual_version_;
}

void LiveDistances::compute_sensitivities(FeatureExtractor& fx,
                                          std::unique_lock<std::mutex>& lock) {
  constexpr double kStep = 0.02;
  const Eigen::VectorXd w = *request_;
  const Eigen::VectorXd reference = reference_input_;
  const std::uint64_t epoch = reference_epoch_;
  request_.reset();
  lock.unlock();
  std::vector<double> result(static_cast<size_t>(w.size()));
  const double d0 = perceptual(fx, w, reference);
  bool superseded = false;
  for (Eigen::Index k = 0; k < w.size() && !superseded; ++k) {
    Eigen::VectorXd wk = w;
    const double h = w[k] + kStep <= 1.0 ? kStep : -kStep;
    wk[k] += h;
    result[static_cast<size_t>(k)] = (perceptual(fx, wk, reference) - d0) / h;
    std::lock_guard<std::mutex> check(mutex_);
    superseded = request_.has_value() || perceptual_request_.has_value() || stop_;
  }
  lock.lock();
  superseded = superseded || epoch != reference_epoch_;
  if (!superseded) sensitivities_ = std::move(result);
}

}  // namespace blendmetric::studio
