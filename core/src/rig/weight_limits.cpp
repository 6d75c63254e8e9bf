#include "blendmetric/rig/weight_limits.h"

#include <algorithm>
#include <cmath>

#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/arkit_names.h"
#include "blendmetric/rig/expression_set.h"  // glob_match

namespace blendmetric {

WeightLimits WeightLimits::full(const Rig& rig) {
  return {Eigen::VectorXd::Zero(rig.num_targets()), Eigen::VectorXd::Ones(rig.num_targets())};
}

void WeightLimits::lock(int k, double value) {
  lower[k] = value;
  upper[k] = value;
}

int WeightLimits::num_locked() const {
  int n = 0;
  for (Eigen::Index k = 0; k < lower.size(); ++k) n += locked(static_cast<int>(k)) ? 1 : 0;
  return n;
}

std::string WeightLimits::invalid(const Rig& rig) const {
  const Eigen::Index n = rig.num_targets();
  if (lower.size() != n || upper.size() != n) {
    return "limits: expected " + std::to_string(n) + " targets, got " +
           std::to_string(lower.size());
  }
  double locked_sum = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::string& name = rig.target_names[static_cast<size_t>(k)];
    if (!std::isfinite(lower[k]) || !std::isfinite(upper[k]))
      return "limits: target '" + name + "' is not finite";
    if (lower[k] < 0 || upper[k] > 1)
      return "limits: target '" + name + "' outside the rig's [0, 1]";
    if (lower[k] > upper[k])
      return "limits: target '" + name + "' has its lower limit above its upper";
    locked_sum += lower[k];
  }
  if (rig.constraint == WeightConstraint::kSimplex && locked_sum > 1 + 1e-9) {
    return "limits: the lower limits sum to " + std::to_string(locked_sum) +
           ", above the simplex rig's 1";
  }
  return {};
}

Eigen::VectorXd project_weights(const Rig& rig, const WeightLimits& limits,
                                const Eigen::VectorXd& w) {
  if (rig.constraint == WeightConstraint::kBox)
    return w.cwiseMax(limits.lower).cwiseMin(limits.upper);
  return project_bounded_simplex(w, limits.lower, limits.upper, 1.0);
}

std::vector<int> targets_named(const Rig& rig, const std::string& spec, const std::string& field) {
  std::vector<int> out;
  const int exact = rig.target_index(spec);
  if (exact >= 0) return {exact};
  for (int k = 0; k < rig.num_targets(); ++k) {
    const std::string& name = rig.target_names[static_cast<size_t>(k)];
    if (glob_match(spec, name) || arkit_region(name) == spec) out.push_back(k);
  }
  if (out.empty()) {
    // An ARKit shape in another spelling (eyeBlinkLeft for ICT's eyeBlink_L) or without
    // its side (eyeBlink: both halves); not one half standing for a whole target.
    for (const auto& [k, coefficient] : resolve_arkit_target(rig, spec))
      if (coefficient == 1.0) out.push_back(k);
    std::sort(out.begin(), out.end());
  }
  if (out.empty()) {
    throw InputError(field + ": '" + spec + "' matches no target of rig '" + rig.name +
                     "' (a name, a glob such as 'mouth*', a region: brow, eye, cheek, nose, "
                     "jaw, mouth, or an ARKit shape such as eyeBlinkLeft)");
  }
  return out;
}

void apply_limit_specs(const Rig& rig, WeightLimits& limits, const std::vector<std::string>& locks,
                       const std::vector<std::string>& ranges, const Eigen::VectorXd* current) {
  auto number = [](const std::string& text, const std::string& field, const std::string& spec) {
    double v;
    if (!parse_finite_double(text, v))
      throw InputError(field + ": '" + spec + "': '" + text + "' is not a number");
    return v;
  };
  for (const std::string& spec : locks) {
    const size_t eq = spec.find('=');
    const std::vector<int> ks = targets_named(rig, spec.substr(0, eq), "--lock");
    for (int k : ks) {
      const double v = eq != std::string::npos ? number(spec.substr(eq + 1), "--lock", spec)
                       : current               ? (*current)[k]
                                               : 0.0;
      limits.lock(k, v);
    }
  }
  for (const std::string& spec : ranges) {
    const size_t eq = spec.find('='), colon = spec.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos) {
      throw InputError("--limit: '" + spec + "': expected NAMES=LO:HI (e.g. jawOpen=0:0.3)");
    }
    const double lo = number(spec.substr(eq + 1, colon - eq - 1), "--limit", spec);
    const double hi = number(spec.substr(colon + 1), "--limit", spec);
    for (int k : targets_named(rig, spec.substr(0, eq), "--limit")) {
      limits.lower[k] = lo;
      limits.upper[k] = hi;
    }
  }
  if (const std::string bad = limits.invalid(rig); !bad.empty()) throw InputError(bad);
}

}  // namespace blendmetric
