// The value range a scalar overlay maps onto its colour map.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmetric::render {

enum class ColorMapKind { kViridis, kDiverging };

struct ScalarRange {
  double min = 0.0, max = 1.0;
  // Every finite value within the resolution of one value (`value`): there is nothing to
  // tell apart, and a colour bar says so instead of inventing a scale.
  bool flat = false;
  double value = 0.0;
};

// A robust default range: the [clip, 1 - clip] quantiles of the finite values (linear
// interpolation between order statistics), so a few extreme vertices (mesh borders,
// creases) do not wash out the rest. With `symmetric` (signed fields on a diverging map)
// the range is [-a, a], a the (1 - clip) quantile of |value|, so zero stays white.
// `resolution` (the field's units, e.g. overlay_resolution()) is the smallest difference
// that means anything: when all finite values lie within it of each other (of zero, for
// `symmetric`) the field is flat, mapped to the low end of the colour map (the middle,
// zero, of a symmetric one) with range [value, value + resolution] ([-r, r]). When the
// quantiles coincide but the field is not flat the full range is used. Empty or all-NaN
// input gives a flat [0, 1].
ScalarRange robust_range(const Eigen::VectorXd& values, bool symmetric, double clip = 0.02,
                         double resolution = 0.0);

// One range for several fields shown side by side (the same colour means the same value
// in each): robust_range of all their finite values together.
ScalarRange shared_robust_range(const std::vector<const Eigen::VectorXd*>& fields, bool symmetric,
                                double clip = 0.02, double resolution = 0.0);

// The colour bar's labels, top to bottom: max, middle, min (3 significant digits); or one
// label for a flat field: "no difference" when its value is within the range's width of
// zero (a difference field of rounding noise), else "constant <value>".
std::vector<std::string> color_bar_labels(const ScalarRange& range);

// Texture colours of `map` at t in [0, 1], 256 RGB samples (core's viridis/diverging).
std::string colormap_texels(ColorMapKind map);

}  // namespace blendmetric::render
