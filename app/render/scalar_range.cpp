#include "scalar_range.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "blendmetric/report/colormap.h"

namespace blendmetric::render {
namespace {

double quantile(std::vector<double>& v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(i), v.end());
  const double a = v[i];
  if (i + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + static_cast<long>(i) + 1, v.end());
  return a + (pos - static_cast<double>(i)) * (b - a);
}

}  // namespace

ScalarRange robust_range(const Eigen::VectorXd& values, bool symmetric, double clip) {
  std::vector<double> v;
  v.reserve(static_cast<size_t>(values.size()));
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(symmetric ? std::abs(x) : x);
  }
  if (v.empty()) return {};
  clip = std::clamp(clip, 0.0, 0.5);
  if (symmetric) {
    const double a = quantile(v, 1.0 - clip);
    return a > 0 ? ScalarRange{-a, a} : ScalarRange{-0.5, 0.5};
  }
  const double lo = quantile(v, clip);
  const double hi = quantile(v, 1.0 - clip);
  if (!(hi > lo)) return {lo - 0.5, lo + 0.5};
  return {lo, hi};
}

std::string colormap_texels(ColorMapKind map) {
  std::string texels(256 * 3, '\0');
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0;
    const Rgb c = map == ColorMapKind::kViridis ? viridis(t) : diverging(t);
    for (int k = 0; k < 3; ++k) texels[static_cast<size_t>(3 * i + k)] = static_cast<char>(c[static_cast<size_t>(k)]);
  }
  return texels;
}

}  // namespace blendmetric::render
