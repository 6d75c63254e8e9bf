#include "blendmetric/geometry/spatial_grid.h"

#include <algorithm>
#include <cmath>

namespace blendmetric {

void SpatialGrid::build(const Positions& points, double cell_size) {
  points_ = &points;
  const Eigen::Index n = points.rows();
  origin_ = n ? Eigen::RowVector3d(points.colwise().minCoeff()) : Eigen::RowVector3d::Zero();
  const Eigen::RowVector3d extent =
      n ? Eigen::RowVector3d(points.colwise().maxCoeff() - origin_) : Eigen::RowVector3d::Zero();
  // Cap the dense cell array at ~8 cells per point so a tiny radius on a big box
  // cannot exhaust memory; larger cells only cost extra distance tests.
  cell_ = std::max(cell_size, 1e-12);
  const double max_cells = 8.0 * static_cast<double>(std::max<Eigen::Index>(n, 1)) + 64.0;
  while (true) {
    double total = 1;
    for (int c = 0; c < 3; ++c) {
      dims_[c] = static_cast<std::int64_t>(std::floor(extent[c] / cell_)) + 1;
      total *= static_cast<double>(dims_[c]);
    }
    if (total <= max_cells) break;
    cell_ *= 1.5;
  }
  const std::int64_t ncells = dims_[0] * dims_[1] * dims_[2];
  std::vector<std::int64_t> point_cell(static_cast<size_t>(n));
  cell_start_.assign(static_cast<size_t>(ncells) + 1, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    std::int64_t idx[3];
    for (int c = 0; c < 3; ++c) {
      idx[c] = std::clamp<std::int64_t>(
          static_cast<std::int64_t>(std::floor((points(i, c) - origin_[c]) / cell_)), 0,
          dims_[c] - 1);
    }
    point_cell[i] = key(idx[0], idx[1], idx[2]);
    ++cell_start_[point_cell[i] + 1];
  }
  for (std::int64_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_points_.resize(static_cast<size_t>(n));
  std::vector<int> cursor(cell_start_.begin(), cell_start_.end() - 1);
  for (Eigen::Index i = 0; i < n; ++i) cell_points_[cursor[point_cell[i]]++] = static_cast<int>(i);
}

}  // namespace blendmetric
