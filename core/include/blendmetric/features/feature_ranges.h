// Min-max normalisation of features to [0, 1] over a set of expressions, with the
// ranges kept so they can be saved (metric.json) and applied to new expressions.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmetric {

// How a range maps a raw feature:
//   kMinMax  (f - min) / (max - min), the paper's min-max over a set of expressions;
//   kRigSpan (f - min) / (max - min) with min the rig's neutral and max - min the rig's
//            span (rig_span.h), then soft-clamped: x -> kSoftClampSpans asinh(x /
//            kSoftClampSpans), linear within a few spans and logarithmic beyond, so a face
//            far outside the rig's span cannot explode a distance. Region features are
//            already in span units (region_features.h) and stay linear.
enum class FeatureScaling { kMinMax, kRigSpan };
inline constexpr double kSoftClampSpans = 4.0;

struct FeatureRanges {
  std::vector<std::string> names;
  Eigen::VectorXd min, max;
  FeatureScaling scaling = FeatureScaling::kMinMax;
};

// The soft clamp of kRigSpan and its derivative.
double soft_clamp(double x);
double soft_clamp_derivative(double x);
// Whether feature j of `ranges` is soft-clamped (kRigSpan, not a region feature).
bool is_soft_clamped(const FeatureRanges& ranges, size_t j);

// Column-wise ranges of `rows` (one expression per row).
FeatureRanges fit_ranges(const Eigen::MatrixXd& rows, const std::vector<std::string>& names);
// rows(:, j) = (rows(:, j) - min_j) / (max_j - min_j); a column with max == min maps
// to 0. Under kMinMax values outside the fitted range map outside [0, 1] (not clamped),
// so distances of new expressions stay faithful; under kRigSpan the soft clamp follows.
void apply_ranges(const FeatureRanges& ranges, Eigen::MatrixXd& rows);
void apply_ranges(const FeatureRanges& ranges, Eigen::Ref<Eigen::VectorXd> row);

}  // namespace blendmetric
