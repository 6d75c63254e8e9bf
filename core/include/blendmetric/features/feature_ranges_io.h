// The feature-ranges file (`features --normalize --ranges-out`): the per-feature ranges
// of a normalisation kept so they can be applied to new expressions.
//
//   {"format": "blendmetric-feature-ranges", "version": 1,
//    "scaling": "rig-span",                      (only for kRigSpan; absent: min-max)
//    "features": [{"name": "...", "min": ..., "max": ...}, ...]}
#pragma once

#include <filesystem>
#include <string>

#include "blendmetric/features/feature_ranges.h"

namespace blendmetric {

// Writes `ranges` (names, min, max of one length; min <= max, finite) to `path`
// atomically, numbers in their shortest exact form. Throws InputError naming the field
// when the ranges are inconsistent.
void save_feature_ranges(const FeatureRanges& ranges, const std::filesystem::path& path);

// Reads a feature-ranges document; `source` names it in errors. Every failure is one
// InputError "<source>: field '<path>': <what>" (format, version, features[j].min, ...).
FeatureRanges parse_feature_ranges(const std::string& text, const std::string& source);
FeatureRanges load_feature_ranges(const std::filesystem::path& path);

}  // namespace blendmetric
