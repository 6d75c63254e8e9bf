#include "blendmetric/features/statistics.h"

#include <algorithm>
#include <cmath>

namespace blendmetric {

DescriptiveStatistics describe(const double* values, size_t n, std::vector<double>* scratch) {
  DescriptiveStatistics s;
  if (n == 0) return s;
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += values[i];
  s.mean = sum / static_cast<double>(n);
  double m2 = 0, m3 = 0, m4 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double d = values[i] - s.mean;
    const double d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  const double nn = static_cast<double>(n);
  s.variance = n > 1 ? m2 / (nn - 1) : 0.0;
  m2 /= nn;
  m3 /= nn;
  m4 /= nn;
  // Relative threshold: a spread below double rounding of the mean is no spread at all.
  const double tiny = 1e-28 * std::max(1.0, s.mean * s.mean);
  if (m2 > tiny) {
    s.skewness = m3 / std::pow(m2, 1.5);
    s.kurtosis = m4 / (m2 * m2);
  }
  std::vector<double> local;
  std::vector<double>& buf = scratch ? *scratch : local;
  buf.assign(values, values + n);
  const size_t mid = n / 2;
  std::nth_element(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(mid), buf.end());
  s.median = buf[mid];
  if (n % 2 == 0) {
    const double lower = *std::max_element(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(mid));
    s.median = 0.5 * (s.median + lower);
  }
  return s;
}

}  // namespace blendmetric
