// Perceptually uniform colour maps for heat maps and overlays.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace blendmetric {

using Rgb = std::array<std::uint8_t, 3>;

// Viridis (magnitudes), t in [0, 1] (clamped): piecewise-linear through nine samples
// of the matplotlib map.
Rgb viridis(double t);
// A diverging blue-white-red map for signed values (t = 0.5 is zero, white).
Rgb diverging(double t);
// "#rrggbb".
std::string to_hex(const Rgb& c);

}  // namespace blendmetric
