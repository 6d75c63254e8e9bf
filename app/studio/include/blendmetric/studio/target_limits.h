// What an animator holds still or bounds when fitting part of the face: per target a
// lock (the fit keeps the slider's current value) and a [min, max] range inside [0, 1]
// the fit stays within. The morph panel edits them, the fit reads them as WeightLimits,
// the session keeps them by target name.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"
#include "blendmetric/rig/weight_limits.h"

namespace blendmetric::studio {

class TargetLimits {
 public:
  // num_targets targets, none locked, each range [0, 1].
  explicit TargetLimits(int num_targets);

  bool locked(int k) const { return locked_[static_cast<size_t>(k)]; }
  void set_locked(int k, bool locked) { locked_[static_cast<size_t>(k)] = locked; }
  int num_locked() const;
  double min(int k) const { return lower_[k]; }
  double max(int k) const { return upper_[k]; }
  // Sets target k's range, each end clamped to [0, 1] and max raised to min when below.
  void set_range(int k, double min, double max);
  // Whether target k's range is narrower than [0, 1].
  bool limited(int k) const { return lower_[k] > 0 || upper_[k] < 1; }
  // Whether any target is locked or limited (else the fit needs no limits).
  bool any() const;

  // The limits of a fit starting from `current` (num_targets weights): locked targets
  // held at their current value, the others within their range.
  WeightLimits for_fit(const Eigen::VectorXd& current) const;

 private:
  std::vector<bool> locked_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace blendmetric::studio
