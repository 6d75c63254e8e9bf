// The value range a scalar overlay maps onto its colour map.
#pragma once

#include <Eigen/Core>
#include <string>

namespace blendmetric::render {

enum class ColorMapKind { kViridis, kDiverging };

struct ScalarRange {
  double min = 0.0, max = 1.0;
};

// A robust default range: the [clip, 1 - clip] quantiles of the finite values (linear
// interpolation between order statistics), so a few extreme vertices (mesh borders,
// creases) do not wash out the rest. With `symmetric` (signed fields on a diverging map)
// the range is [-a, a], a the (1 - clip) quantile of |value|, so zero stays white.
// Empty or all-NaN input gives [0, 1]; a constant field gives [c - 0.5, c + 0.5].
ScalarRange robust_range(const Eigen::VectorXd& values, bool symmetric, double clip = 0.02);

// Texture colours of `map` at t in [0, 1], 256 RGB samples (core's viridis/diverging).
std::string colormap_texels(ColorMapKind map);

}  // namespace blendmetric::render
