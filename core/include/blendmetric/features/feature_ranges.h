// Min-max normalisation of features to [0, 1] over a set of expressions, with the
// ranges kept so they can be saved (metric.json) and applied to new expressions.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmetric {

struct FeatureRanges {
  std::vector<std::string> names;
  Eigen::VectorXd min, max;
};

// Column-wise ranges of `rows` (one expression per row).
FeatureRanges fit_ranges(const Eigen::MatrixXd& rows, const std::vector<std::string>& names);
// rows(:, j) = (rows(:, j) - min_j) / (max_j - min_j); a column with max == min maps
// to 0. Values outside the fitted range map outside [0, 1] (not clamped), so distances
// of new expressions stay faithful.
void apply_ranges(const FeatureRanges& ranges, Eigen::MatrixXd& rows);
void apply_ranges(const FeatureRanges& ranges, Eigen::Ref<Eigen::VectorXd> row);

}  // namespace blendmetric
