// Preprocessing of paper section 3.5: centre at the origin and scale to the unit
// bounding box (the largest side becomes 1).
#pragma once

#include <vector>

#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

struct UnitBoxTransform {
  Eigen::RowVector3d center = Eigen::RowVector3d::Zero();  // bounding-box centre
  double scale = 1.0;                                      // 1 / largest box side
};

// The transform taking the bounding box of `points` (restricted to `subset` when it is
// not empty) to a box centred at the origin whose largest side is 1. A box of zero
// size gives scale 1.
UnitBoxTransform unit_box_transform(const Positions& points, const std::vector<int>& subset = {});

// out = (points - center) * scale. `out` may alias `points`.
void apply_transform(const UnitBoxTransform& t, const Positions& points, Positions& out);

}  // namespace blendmetric
