#include "blendmetric/render/scalar_range.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

ScalarRange robust_range(const Eigen::VectorXd& values, bool symmetric, double clip,
                         double resolution) {
  return shared_robust_range({&values}, symmetric, clip, resolution);
}

ScalarRange shared_robust_range(const std::vector<const Eigen::VectorXd*>& fields, bool symmetric,
                                double clip, double resolution) {
  std::vector<double> v;
  for (const Eigen::VectorXd* f : fields) {
    for (double x : *f) {
      if (std::isfinite(x)) v.push_back(symmetric ? std::abs(x) : x);
    }
  }
  resolution = std::isfinite(resolution) ? std::max(0.0, resolution) : 0.0;
  const double width = resolution > 0 ? resolution : 0.5;
  if (v.empty()) return {0.0, 1.0, true, 0.0};
  const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
  const double lo_all = *lo_it, hi_all = *hi_it;
  clip = std::clamp(clip, 0.0, 0.5);
  if (symmetric) {
    if (hi_all <= resolution) return {-width, width, true, 0.0};
    double a = quantile(v, 1.0 - clip);
    if (!(a > 0)) a = hi_all;
    return {-a, a, false, 0.0};
  }
  if (hi_all - lo_all <= resolution) {
    const double c = 0.5 * (lo_all + hi_all);
    return {c, c + (resolution > 0 ? resolution : 1.0), true, c};
  }
  double lo = quantile(v, clip);
  double hi = quantile(v, 1.0 - clip);
  if (!(hi > lo)) {
    lo = lo_all;
    hi = hi_all;
  }
  return {lo, hi, false, 0.0};
}

std::vector<std::string> color_bar_labels(const ScalarRange& range) {
  char buf[48];
  if (range.flat) {
    if (std::abs(range.value) <= range.max - range.min) return {"no difference"};
    std::snprintf(buf, sizeof buf, "constant %.3g", range.value);
    return {buf};
  }
  std::vector<std::string> out;
  for (double x : {range.max, 0.5 * (range.min + range.max), range.min}) {
    std::snprintf(buf, sizeof buf, "%.3g", x);
    out.push_back(buf);
  }
  return out;
}

std::string colormap_texels(ColorMapKind map) {
  std::string texels(256 * 3, '\0');
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0;
    const Rgb c = map == ColorMapKind::kViridis ? viridis(t) : diverging(t);
    for (int k = 0; k < 3; ++k)
      texels[static_cast<size_t>(3 * i + k)] = static_cast<char>(c[static_cast<size_t>(k)]);
  }
  return texels;
}

}  // namespace blendmetric::render
