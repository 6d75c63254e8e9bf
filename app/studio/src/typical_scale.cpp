#include "blendmetric/studio/typical_scale.h"

#include <cmath>
#include <cstdio>
#include <exception>

namespace blendmetric::studio {

double typical_median(const TypicalDistances& typical, Measure measure) {
  switch (measure) {
    case Measure::kEuclidean:
      return typical.median_euclidean;
    case Measure::kParametric:
      return typical.median_parametric;
    case Measure::kPerceptual:
      return typical.median_perceptual;
  }
  return 0.0;
}

std::string typical_ratio_text(double value, double typical) {
  if (!std::isfinite(value) || !std::isfinite(typical) || typical <= 0) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2gx a typical target", value / typical);
  return buf;
}

std::string distance_text(double value, const std::optional<TypicalDistances>& typical,
                          Measure measure) {
  if (!std::isfinite(value)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", value);
  const std::string ratio =
      typical ? typical_ratio_text(value, typical_median(*typical, measure)) : "";
  return ratio.empty() ? buf : std::string(buf) + " (" + ratio + ")";
}

std::string typical_ratio_help(int num_targets) {
  return "Relative to this rig's typical single-target distance: the median, over its " +
         std::to_string(num_targets) +
         " targets, of the distance from the neutral face to one target alone at weight 1, "
         "by the same measure. 1x: as different as a typical target; 0.1x: a tenth of one.";
}

TypicalScale::TypicalScale(const Rig& rig) : rig_(rig), worker_([this] { worker_loop(); }) {}

TypicalScale::~TypicalScale() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    cancel_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void TypicalScale::compute(const LearnedMetric& metric, const FeatureOptions& options) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    request_ = Request{metric, options};
    result_.reset();
    cancel_ = working_;  // the one in progress is superseded
  }
  cv_.notify_all();
}

std::optional<TypicalDistances> TypicalScale::distances() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return result_;
}

void TypicalScale::wait() const {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !working_ && !request_; });
}

void TypicalScale::worker_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait(lock, [this] { return stop_ || request_.has_value(); });
    if (stop_) return;
    const Request r = std::move(*request_);
    request_.reset();
    working_ = true;
    cancel_ = false;
    lock.unlock();       // the UI reads distances() (none yet) meanwhile
    TypicalDistances d;  // medians 0 (no ratio shown) when the rig cannot say
    bool cancelled = false;
    try {
      RunControl control;
      control.cancel = &cancel_;
      d = typical_distances(rig_, r.metric, r.options, control);
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const std::exception&) {
    }
    lock.lock();
    working_ = false;
    // A newer request supersedes this result (and cancelled this one).
    if (!request_ && !cancelled) result_ = std::move(d);
    cv_.notify_all();
  }
}

}  // namespace blendmetric::studio
