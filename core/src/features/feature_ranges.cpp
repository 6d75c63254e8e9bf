#include "blendmetric/features/feature_ranges.h"

namespace blendmetric {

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
