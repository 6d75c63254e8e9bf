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
DescriptiveStatistics describe(const double* values, size_t n,
                               std::vector<double>* scratch = nullptr);

// Gradient of the five statistics of describe() with respect to each value, for
// gradient-based fitting (the fitting assistant differentiates features through them).
//
// Inputs:
//   values  n values
// Outputs:
//   mean, variance, skewness, kurtosis, median  each n entries (resized): d stat / d value_i.
//   Where describe() returns 0 in place of NaN (zero spread) skewness and kurtosis get a
//   zero gradient; the median's is 1 at the middle value (1/2 at each of the two middle
//   values for even n), the one-sided derivative that nth_element's choice among tied
//   values gives.
// `index_scratch` (optional) avoids an allocation.
struct StatisticsGradient {
  std::vector<double> mean, variance, skewness, kurtosis, median;
};
void describe_gradient(const double* values, size_t n, StatisticsGradient& out,
                       std::vector<int>* index_scratch = nullptr);

}  // namespace blendmetric
