#include "blendmetric/features/feature_ranges.h"

#include <cmath>

#include "blendmetric/features/region_features.h"

namespace blendmetric {

double soft_clamp(double x) { return kSoftClampSpans * std::asinh(x / kSoftClampSpans); }
double soft_clamp_derivative(double x) {
  const double t = x / kSoftClampSpans;
  return 1.0 / std::sqrt(1.0 + t * t);
}

bool is_soft_clamped(const FeatureRanges& ranges, size_t j) {
  return ranges.scaling == FeatureScaling::kRigSpan &&
         !(j < ranges.names.size() && is_region_feature(ranges.names[j]));
}

FeatureRanges fit_ranges(const Eigen::MatrixXd& rows, const std::vector<std::string>& names) {
  FeatureRanges r;
  r.names = names;
  if (rows.rows() == 0) {
    r.min = r.max = Eigen::VectorXd::Zero(rows.cols());
    return r;
  }
  r.min = rows.colwise().minCoeff().transpose();
  r.max = rows.colwise().maxCoeff().transpose();
  return r;
}

void apply_ranges(const FeatureRanges& ranges, Eigen::Ref<Eigen::VectorXd> row) {
  for (Eigen::Index j = 0; j < row.size(); ++j) {
    const double span = ranges.max[j] - ranges.min[j];
    row[j] = span > 0 ? (row[j] - ranges.min[j]) / span : 0.0;
    if (is_soft_clamped(ranges, static_cast<size_t>(j))) row[j] = soft_clamp(row[j]);
  }
}

void apply_ranges(const FeatureRanges& ranges, Eigen::MatrixXd& rows) {
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    Eigen::VectorXd r = rows.row(i).transpose();
    apply_ranges(ranges, r);
    rows.row(i) = r.transpose();
  }
}

}  // namespace blendmetric
