#include "blendmetric/studio/target_limits.h"

#include <algorithm>

namespace blendmetric::studio {

TargetLimits::TargetLimits(int num_targets)
    : locked_(static_cast<size_t>(num_targets), false),
      lower_(Eigen::VectorXd::Zero(num_targets)),
      upper_(Eigen::VectorXd::Ones(num_targets)) {}

int TargetLimits::num_locked() const {
  return static_cast<int>(std::count(locked_.begin(), locked_.end(), true));
}

bool TargetLimits::any() const {
  for (size_t k = 0; k < locked_.size(); ++k) {
    if (locked_[k] || limited(static_cast<int>(k))) return true;
  }
  return false;
}

void TargetLimits::set_range(int k, double min, double max) {
  lower_[k] = std::clamp(min, 0.0, 1.0);
  upper_[k] = std::max(lower_[k], std::clamp(max, 0.0, 1.0));
}

WeightLimits TargetLimits::for_fit(const Eigen::VectorXd& current) const {
  WeightLimits limits{lower_, upper_};
  for (size_t k = 0; k < locked_.size(); ++k) {
    if (locked_[k]) limits.lock(static_cast<int>(k), current[static_cast<Eigen::Index>(k)]);
  }
  return limits;
}

}  // namespace blendmetric::studio
