// Derived targets: new morph targets defined as weighted sums of a rig's targets, e.g.
// happy = mouthSmile_L + mouthSmile_R + cheekSquint_L + cheekSquint_R. A preset file:
//   { "format": "blendmetric-derived-targets", "version": 1, "name": "...",
//     "constraint": "simplex",
//     "targets": [ {"name": "happy", "mix": {"mouthSmile_L": 0.9, ...}}, ... ] }
// The shipped preset "facs-emotions" holds FACS-based prototypes of the paper's five
// emotions for ARKit-named rigs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct DerivedTargetPreset {
  std::string name;
  WeightConstraint constraint = WeightConstraint::kSimplex;
  std::vector<std::string> target_names;
  // mix[k] = (base target name, coefficient) pairs of derived target k.
  std::vector<std::vector<std::pair<std::string, double>>> mix;
};

// Reads a preset from JSON text; `source` names it in errors.
DerivedTargetPreset parse_derived_preset(const std::string& json_text, const std::string& source);
// Loads a preset by shipped name ("facs-emotions") or file path.
DerivedTargetPreset load_derived_preset(const std::string& name_or_path);

// The base rig with its targets replaced by the preset's derived targets (deltas are the
// coefficient-weighted sums of the base deltas) and the preset's constraint. The
// neutral, feature region and landmarks are kept. Throws InputError naming the preset
// and the target name if a mixed target does not exist in `base`.
Rig derive_targets(const Rig& base, const DerivedTargetPreset& preset);

}  // namespace blendmetric
