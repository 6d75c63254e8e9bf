#include "blendmetric/metric/vertex_distance.h"

#include <numeric>

#include "blendmetric/features/preprocessing.h"

namespace blendmetric {

VertexDistance::VertexDistance(const Rig& rig) : rig_(rig), region_(rig.feature_region) {
  if (region_.empty()) {
    region_.resize(static_cast<size_t>(rig.num_vertices()));
    std::iota(region_.begin(), region_.end(), 0);
  }
  scale_ = unit_box_transform(rig.neutral.vertices, rig.feature_region).scale;
  region_deltas_.resize(3 * static_cast<Eigen::Index>(region_.size()), rig.num_targets());
  for (size_t i = 0; i < region_.size(); ++i) {
    region_deltas_.middleRows(3 * static_cast<Eigen::Index>(i), 3) = rig.deltas.middleRows(3 * region_[i], 3);
  }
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
