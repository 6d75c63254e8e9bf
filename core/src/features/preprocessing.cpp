#include "blendmetric/features/preprocessing.h"

namespace blendmetric {

UnitBoxTransform unit_box_transform(const Positions& points, const std::vector<int>& subset) {
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector3d hi = -lo;
  auto grow = [&](Eigen::Index i) {
    lo = lo.cwiseMin(points.row(i));
    hi = hi.cwiseMax(points.row(i));
  };
  if (subset.empty()) {
    for (Eigen::Index i = 0; i < points.rows(); ++i) grow(i);
  } else {
    for (int i : subset) grow(i);
  }
  UnitBoxTransform t;
  if (!(hi.array() >= lo.array()).all()) return t;  // no points
  t.center = 0.5 * (lo + hi);
  const double side = (hi - lo).maxCoeff();
  t.scale = side > 0 ? 1.0 / side : 1.0;
  return t;
}

void apply_transform(const UnitBoxTransform& t, const Positions& points, Positions& out) {
  out.resize(points.rows(), 3);
  out = (points.rowwise() - t.center) * t.scale;
}

}  // namespace blendmetric
