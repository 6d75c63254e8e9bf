#include "blendmetric/metric/vertex_distance.h"

#include <numeric>

#include "blendmetric/features/preprocessing.h"

namespace blendmetric {

VertexDistance::VertexDistance(const Rig& rig)
    : region_(feature_vertices(rig)), region_deltas_(deltas_of(rig, region_)) {
  scale_ = unit_box_transform(rig.neutral.vertices, rig.feature_region).scale;
}

double VertexDistance::operator()(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  // The neutral cancels: f_a - f_b = D (a - b).
  const Eigen::VectorXd diff = region_deltas_ * (a - b);
  double sum = 0;
  for (Eigen::Index i = 0; i < diff.size(); i += 3) sum += diff.segment<3>(i).norm();
  return scale_ * sum / static_cast<double>(region_.size());
}

double VertexDistance::between(const Positions& a, const Positions& b) const {
  double sum = 0;
  for (int v : region_) sum += (a.row(v) - b.row(v)).norm();
  return scale_ * sum / static_cast<double>(region_.size());
}

}  // namespace blendmetric
