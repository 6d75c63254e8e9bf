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
    const double lower =
        *std::max_element(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(mid));
    s.median = 0.5 * (s.median + lower);
  }
  return s;
}

void describe_gradient(const double* values, size_t n, StatisticsGradient& g,
                       std::vector<int>* index_scratch) {
  for (auto* v : {&g.mean, &g.variance, &g.skewness, &g.kurtosis, &g.median}) v->assign(n, 0.0);
  if (n == 0) return;
  const double nn = static_cast<double>(n);
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += values[i];
  const double mean = sum / nn;
  double m2 = 0, m3 = 0, m4 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double d = values[i] - mean, d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  m2 /= nn;
  m3 /= nn;
  m4 /= nn;
  // Central moments m_k = 1/n sum (x - mean)^k: d m_k / d x_i = k/n ((x_i - mean)^(k-1) - m_(k-1)),
  // with m_1 = 0 (the mean's own derivative term).
  const double tiny = 1e-28 * std::max(1.0, mean * mean);
  const bool spread = m2 > tiny;
  for (size_t i = 0; i < n; ++i) {
    const double d = values[i] - mean;
    g.mean[i] = 1.0 / nn;
    g.variance[i] = n > 1 ? 2.0 * d / (nn - 1) : 0.0;
    if (spread) {
      const double dm2 = 2.0 * d / nn;
      const double dm3 = 3.0 * (d * d - m2) / nn;
      const double dm4 = 4.0 * (d * d * d - m3) / nn;
      g.skewness[i] = dm3 / std::pow(m2, 1.5) - 1.5 * m3 / std::pow(m2, 2.5) * dm2;
      g.kurtosis[i] = dm4 / (m2 * m2) - 2.0 * m4 / (m2 * m2 * m2) * dm2;
    }
  }
  std::vector<int> local;
  std::vector<int>& idx = index_scratch ? *index_scratch : local;
  idx.resize(n);
  for (size_t i = 0; i < n; ++i) idx[i] = static_cast<int>(i);
  const size_t mid = n / 2;
  auto less = [values](int a, int b) { return values[a] < values[b]; };
  std::nth_element(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(mid), idx.end(), less);
  if (n % 2 == 1) {
    g.median[static_cast<size_t>(idx[mid])] = 1.0;
  } else {
    const int lower =
        *std::max_element(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(mid), less);
    g.median[static_cast<size_t>(idx[mid])] += 0.5;
    g.median[static_cast<size_t>(lower)] += 0.5;
  }
}

}  // namespace blendmetric
