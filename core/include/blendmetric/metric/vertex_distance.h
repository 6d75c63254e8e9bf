// The paper's Euclidean baseline (section 4.2): the mean distance between corresponding
// vertices of two faces after preprocessing (the rig's unit-box transform), over the
// rig's feature region.
#pragma once

#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

class VertexDistance {
 public:
  explicit VertexDistance(const Rig& rig);
  // Mean vertex distance between the blends of weight vectors `a` and `b`, unit-box units.
  double operator()(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  // Mean vertex distance between two full position sets with the rig's vertex order.
  double between(const Positions& a, const Positions& b) const;

 private:
  std::vector<int> region_;
  Eigen::MatrixXd region_deltas_;  // 3R x n
  double scale_ = 1;
};

}  // namespace blendmetric
