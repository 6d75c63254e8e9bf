// The one contract of every long-running call (after Ceres: options in, summary out):
// besides its options it takes a RunControl, one progress callback and one cancel flag,
// and its summary says how the run ended (termination.h).
#pragma once

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace blendmetric {

struct RunControl {
  // The stage by name and the share of the whole run done, 0..1 (non-decreasing).
  std::function<void(const std::string& stage, double fraction)> progress;
  // Set to true (from any thread) to stop; the call checks it between units of work.
  const std::atomic<bool>* cancel = nullptr;

  void report(const std::string& stage, double fraction) const {
    if (progress) progress(stage, fraction);
  }
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  // The control of a part of this run that covers [from, to] of its progress: the part
  // reports 0..1 and this run sees from..to, under the part's stage names or, when
  // `stage` is given, under that one; the same cancel flag.
  RunControl part(double from, double to, const std::string& stage = {}) const;
};

// Thrown by a long-running call that writes files (run_experiment, create_study) or has
// no useful partial answer (simulate_study) when it was cancelled: nothing was written.
class Cancelled : public std::runtime_error {
 public:
  explicit Cancelled(const std::string& what) : std::runtime_error(what + ": cancelled") {}
};

}  // namespace blendmetric
