#include "blendmetric/features/rig_span.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "blendmetric/features/region_features.h"

namespace blendmetric {

Eigen::MatrixXd rig_span_expressions(const Rig& rig, unsigned seed) {
  const int n = rig.num_targets();
  const int mixes = n >= 2 ? kSpanMixes : 0;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(1 + 2 * n + mixes, n);
  for (int k = 0; k < n; ++k) {
    w(1 + 2 * k, k) = 0.5;
    w(2 + 2 * k, k) = 1.0;
  }
  // std::mt19937 is specified to the bit; the draws are mapped by hand (the standard
  // distributions are not portable across libraries).
  std::mt19937 rng(seed);
  auto uniform = [&] { return static_cast<double>(rng()) / 4294967296.0; };
  for (int m = 0; m < mixes; ++m) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const int count = std::min(n, 2 + static_cast<int>(uniform() * 2));
    for (int c = 0; c < count; ++c) {
      int k = static_cast<int>(uniform() * n);
      while (x[k] != 0) k = (k + 1) % n;
      x[k] = 0.3 + 0.7 * uniform();
    }
    w.row(1 + 2 * n + m) = project_weights(rig, x).transpose();
  }
  return w;
}

FeatureRanges fit_rig_span(const Eigen::MatrixXd& f, const std::vector<std::string>& names) {
  FeatureRanges r;
  r.names = names;
  r.scaling = FeatureScaling::kRigSpan;
  const Eigen::Index nf = f.cols();
  r.min = Eigen::VectorXd::Zero(nf);
  r.max = Eigen::VectorXd::Zero(nf);
  for (Eigen::Index j = 0; j < nf; ++j) {
    if (static_cast<size_t>(j) < names.size() && is_region_feature(names[static_cast<size_t>(j)])) {
      r.max[j] = 1;
      continue;
    }
    if (f.rows() == 0) continue;
    const double centre = f(0, j);
    const double span = std::sqrt((f.col(j).array() - centre).square().mean());
    const double magnitude = std::max(1.0, f.col(j).cwiseAbs().maxCoeff());
    r.min[j] = r.max[j] = centre;
    if (std::isfinite(span) && span > kRoundingLevel * magnitude) r.max[j] = centre + span;
  }
  return r;
}

FeatureRanges rig_span_ranges(const Rig& rig, const FeatureOptions& options) {
  FeatureExtractor fx(rig, options);
  const Eigen::MatrixXd w = rig_span_expressions(rig);
  Eigen::MatrixXd f(w.rows(), fx.num_features());
  for (Eigen::Index i = 0; i < w.rows(); ++i)
    f.row(i) = fx.compute(w.row(i).transpose()).transpose();
  return fit_rig_span(f, feature_names(options));
}

}  // namespace blendmetric
