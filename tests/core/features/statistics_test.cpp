#include "blendmetric/features/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

namespace blendmetric {
namespace {

TEST(Statistics, DiscreteUniformMatchesClosedForm) {
  // Values 1..n: mean (n+1)/2, sample variance n(n+1)/12, skewness 0, and the
  // population (biased) kurtosis of a discrete uniform: 3 - 6(n^2+1)/(5(n^2-1)).
  const int n = 101;
  std::vector<double> v(n);
  std::iota(v.begin(), v.end(), 1.0);
  const auto s = describe(v.data(), v.size());
  EXPECT_NEAR(s.mean, (n + 1) / 2.0, 1e-12);
  EXPECT_NEAR(s.variance, n * (n + 1) / 12.0, 1e-9);
  EXPECT_NEAR(s.skewness, 0.0, 1e-12);
  const double n2 = static_cast<double>(n) * n;
  EXPECT_NEAR(s.kurtosis, 3.0 - 6.0 * (n2 + 1) / (5.0 * (n2 - 1)), 1e-12);
  EXPECT_NEAR(s.median, 51.0, 1e-12);
}

TEST(Statistics, BernoulliSampleMatchesClosedForm) {
  // 2 ones in 10 values: the empirical distribution is Bernoulli(p = 0.2), whose
  // skewness is (1-2p)/sqrt(pq) and kurtosis (1-6pq)/(pq) + 3 (non-excess).
  std::vector<double> v(10, 0.0);
  v[3] = v[7] = 1.0;
  const auto s = describe(v.data(), v.size());
  const double p = 0.2, q = 0.8;
  EXPECT_NEAR(s.mean, p, 1e-15);
  EXPECT_NEAR(s.variance, 10.0 * p * q / 9.0, 1e-15);  // N-1 normalisation
  EXPECT_NEAR(s.skewness, (1 - 2 * p) / std::sqrt(p * q), 1e-12);
  EXPECT_NEAR(s.kurtosis, (1 - 6 * p * q) / (p * q) + 3, 1e-12);
  EXPECT_EQ(s.median, 0.0);
}

TEST(Statistics, EvenCountMedianAveragesMiddlePair) {
  std::vector<double> v = {4, 1, 3, 2};
  const auto s = describe(v.data(), v.size());
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  // Hand-computed: m2 = 1.25, m4 = 2.5625, kurtosis = 1.64.
  EXPECT_NEAR(s.kurtosis, 1.64, 1e-12);
}

TEST(Statistics, ConstantAndEmptyInputsStayFinite) {
  std::vector<double> v(7, 3.5);
  const auto s = describe(v.data(), v.size());
  EXPECT_DOUBLE_EQ(s.mean, 3.5);
  EXPECT_EQ(s.variance, 0.0);
  EXPECT_EQ(s.skewness, 0.0);
  EXPECT_EQ(s.kurtosis, 0.0);
  const auto e = describe(nullptr, 0);
  EXPECT_EQ(e.mean, 0.0);
  const double one = 2.0;
  EXPECT_EQ(describe(&one, 1).variance, 0.0);
}

// The closed-form gradient against central differences of describe() itself, on
// skewed values of both parities (the median's derivative picks the middle value(s)).
TEST(Statistics, GradientMatchesCentralDifferences) {
  for (const size_t n : {9u, 10u}) {
    std::vector<double> v(n);
    for (size_t i = 0; i < n; ++i)
      v[i] = std::exp(0.3 * static_cast<double>(i)) + 0.1 * std::sin(7.0 * i);
    StatisticsGradient g;
    describe_gradient(v.data(), n, g);
    const double h = 1e-6;
    for (size_t i = 0; i < n; ++i) {
      std::vector<double> a = v, b = v;
      a[i] += h;
      b[i] -= h;
      const auto sa = describe(a.data(), n), sb = describe(b.data(), n);
      EXPECT_NEAR(g.mean[i], (sa.mean - sb.mean) / (2 * h), 1e-7);
      EXPECT_NEAR(g.variance[i], (sa.variance - sb.variance) / (2 * h), 1e-6);
      EXPECT_NEAR(g.skewness[i], (sa.skewness - sb.skewness) / (2 * h), 1e-6);
      EXPECT_NEAR(g.kurtosis[i], (sa.kurtosis - sb.kurtosis) / (2 * h), 1e-6);
      EXPECT_NEAR(g.median[i], (sa.median - sb.median) / (2 * h), 1e-6);
    }
  }
  // Constant values: skewness and kurtosis are defined as 0, and so are their gradients.
  std::vector<double> c(5, 2.0);
  StatisticsGradient g;
  describe_gradient(c.data(), c.size(), g);
  for (double x : g.skewness) EXPECT_EQ(x, 0.0);
  EXPECT_DOUBLE_EQ(std::accumulate(g.median.begin(), g.median.end(), 0.0), 1.0);
}

}  // namespace
}  // namespace blendmetric
