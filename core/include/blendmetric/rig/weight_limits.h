// Where a fit may move the weights: per target a lower and an upper limit inside the
// rig's [0, 1], a locked target having lower == upper (the value it keeps). An animator
// fitting "the mouth only" locks the brows and eyes at their current values; limiting
// jawOpen to [0, 0.3] keeps a fit from opening the jaw further. The feasible set is the
// rig's constraint intersected with the limits (on a simplex rig: lower <= w <= upper
// and sum w <= 1).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct WeightLimits {
  Eigen::VectorXd lower, upper;  // num_targets() each, 0 <= lower <= upper <= 1

  // [0, 1] for every target of `rig`: the rig's constraint alone.
  static WeightLimits full(const Rig& rig);
  // Holds target k at `value`.
  void lock(int k, double value);
  bool locked(int k) const { return lower[k] == upper[k]; }
  int num_locked() const;
  // Empty when valid for `rig`; else "limits: why" naming the first bad target (sizes,
  // order, outside [0, 1], or locked values summing above 1 on a simplex rig).
  std::string invalid(const Rig& rig) const;
};

// The Euclidean projection of `weights` onto the rig's constraint within `limits`:
// clamp(w - tau, lower, upper) with tau >= 0 the smallest value meeting sum <= 1 on a
// simplex rig (tau = 0 on a box rig). `limits` must be valid.
Eigen::VectorXd project_weights(const Rig& rig, const WeightLimits& limits,
                                const Eigen::VectorXd& weights);

// Targets a spec names: a target name, a glob over the names ('mouth*', '*_L'), a face
// region of the ARKit vocabulary ("brow", "eye", "cheek", "nose", "jaw", "mouth",
// "tongue": every target arkit_region() places there); failing those, an ARKit shape in
// any spelling (arkit_names.h: "eyeBlinkLeft" is ICT's "eyeBlink_L", an unsided
// "eyeBlink" both halves). Sorted, unique; InputError naming `field` when the spec
// matches no target.
std::vector<int> targets_named(const Rig& rig, const std::string& spec, const std::string& field);

// Applies command-line specs to `limits`: each of `locks` is NAMES[=VALUE] (held at VALUE,
// default `current` of each target, or 0 without `current`), each of `ranges` is
// NAMES=LO:HI; NAMES as targets_named(). InputError naming the field ("--lock",
// "--limit") and the spec when it is malformed, and when the result is invalid.
void apply_limit_specs(const Rig& rig, WeightLimits& limits, const std::vector<std::string>& locks,
                       const std::vector<std::string>& ranges,
                       const Eigen::VectorXd* current = nullptr);

}  // namespace blendmetric
