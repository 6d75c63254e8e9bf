// Descriptive statistics as Matlab computes them (the paper's tool).
#pragma once

#include <cstddef>
#include <vector>

namespace blendmetric {

struct DescriptiveStatistics {
  double mean = 0;
  double variance = 0;  // sample variance, normalised by N-1 (Matlab var); 0 when N = 1
  double skewness = 0;  // biased: m3 / m2^1.5 (Matlab skewness(x), flag 1)
  double kurtosis = 0;  // biased, not excess: m4 / m2^2 (Matlab kurtosis(x), flag 1)
  double median = 0;    // middle value, or the mean of the two middle values
};

// Statistics of values[0..n). m_k are central moments normalised by N. Where Matlab
// returns NaN (N = 0, or zero variance for skewness and kurtosis) these return 0, so a
// feature vector is always finite. `scratch` (optional) avoids an allocation for the
// median's partial sort.
DescriptiveStatistics describe(const double* values, size_t n, std::vector<double>* scratch = nullptr);

}  // namespace blendmetric
