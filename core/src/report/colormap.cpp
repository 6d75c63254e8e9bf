#include "blendmetric/report/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace blendmetric {
namespace {

template <size_t N>
Rgb interpolate(const std::array<Rgb, N>& keys, double t) {
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(N - 1);
  const size_t i = std::min(static_cast<size_t>(t), N - 2);
  const double f = t - static_cast<double>(i);
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    out[c] = static_cast<std::uint8_t>(std::lround(keys[i][c] + f * (keys[i + 1][c] - keys[i][c])));
  }
  return out;
}

}  // namespace

Rgb viridis(double t) {
  static const std::array<Rgb, 9> keys = {{{0x44, 0x01, 0x54},
                                           {0x47, 0x2d, 0x7b},
                                           {0x3b, 0x52, 0x8b},
                                           {0x2c, 0x72, 0x8e},
                                           {0x21, 0x91, 0x8c},
                                           {0x28, 0xae, 0x80},
                                           {0x5e, 0xc9, 0x62},
                                           {0xad, 0xdc, 0x30},
                                           {0xfd, 0xe7, 0x25}}};
  return interpolate(keys, t);
}

Rgb diverging(double t) {
  // ColorBrewer RdBu endpoints, reversed so low is blue and high is red.
  static const std::array<Rgb, 5> keys = {{{0x21, 0x66, 0xac},
                                           {0x92, 0xc5, 0xde},
                                           {0xf7, 0xf7, 0xf7},
                                           {0xf4, 0xa5, 0x82},
                                           {0xb2, 0x18, 0x2b}}};
  return interpolate(keys, t);
}

std::string to_hex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

}  // namespace blendmetric
