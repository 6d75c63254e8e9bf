// Uniform hash grid over points for fixed-radius neighbour queries in O(neighbours)
// instead of O(N) per query.
#pragma once

#include <cstdint>
#include <vector>

#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

class SpatialGrid {
 public:
  // Builds a grid with cubic cells of side `cell_size` (> 0) over `points`. The grid
  // keeps a pointer to `points`, which must outlive it and stay unchanged.
  void build(const Positions& points, double cell_size);

  // Calls visit(j, squared_distance) for every point j with |p_j - q| <= radius.
  // Cost is proportional to the points in the cells the query ball overlaps.
  template <class Visit>
  void for_each_within(const Eigen::RowVector3d& q, double radius, Visit&& visit) const;

  // Writes to ids[0 .. count) the indices of the points within `radius` of q that
  // keep(j) accepts, in the grid's order, and returns count. No branch per point (for hot
  // loops, where the distance test would mispredict): every point of the cells the ball's
  // bounding box overlaps is written, the slot advancing past it only when it is kept, so
  // ids must hold as many entries as the grid has points.
  template <class Keep>
  int compact_within(const Eigen::RowVector3d& q, double radius, Keep&& keep, int* ids) const;

  double cell_size() const { return cell_; }

 private:
  // Calls visit_run(ids, count) for the contiguous runs of point indices of the cells the
  // bounding box of the ball (q, radius) overlaps: a superset of the points within it.
  template <class VisitRun>
  void for_each_candidate_run(const Eigen::RowVector3d& q, double radius,
                              VisitRun&& visit_run) const;

  // Inline: a query computes one per row of cells.
  std::int64_t key(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return (z * dims_[1] + y) * dims_[0] + x;
  }
  const Positions* points_ = nullptr;
  double cell_ = 1;
  Eigen::RowVector3d origin_;
  std::int64_t dims_[3] = {1, 1, 1};
  std::vector<int> cell_start_;  // dims product + 1 entries (dense; sized for bbox)
  std::vector<int> cell_points_;
};

template <class VisitRun>
void SpatialGrid::for_each_candidate_run(const Eigen::RowVector3d& q, double radius,
                                         VisitRun&& visit_run) const {
  std::int64_t lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = static_cast<std::int64_t>(std::floor((q[c] - radius - origin_[c]) / cell_));
    hi[c] = static_cast<std::int64_t>(std::floor((q[c] + radius - origin_[c]) / cell_));
    if (lo[c] < 0) lo[c] = 0;
    if (hi[c] > dims_[c] - 1) hi[c] = dims_[c] - 1;
    if (lo[c] > hi[c]) return;
  }
  for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
      // The cells of one row are contiguous.
      const std::int64_t row = key(lo[0], y, z);
      const int begin = cell_start_[row];
      const int end = cell_start_[row + (hi[0] - lo[0]) + 1];
      if (end > begin) visit_run(cell_points_.data() + begin, end - begin);
    }
  }
}

template <class Visit>
void SpatialGrid::for_each_within(const Eigen::RowVector3d& q, double radius, Visit&& visit) const {
  const Positions& P = *points_;
  const double r2 = radius * radius;
  for_each_candidate_run(q, radius, [&](const int* ids, int count) {
    for (int i = 0; i < count; ++i) {
      const int j = ids[i];
      const double dx = P(j, 0) - q[0], dy = P(j, 1) - q[1], dz = P(j, 2) - q[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 <= r2) visit(j, d2);
    }
  });
}

template <class Keep>
int SpatialGrid::compact_within(const Eigen::RowVector3d& q, double radius, Keep&& keep,
                                int* ids) const {
  const double* P = points_->data();  // row-major
  const double r2 = radius * radius;
  int kept = 0;
  for_each_candidate_run(q, radius, [&](const int* run, int count) {
    for (int i = 0; i < count; ++i) {
      const int j = run[i];
      const double dx = P[3 * j] - q[0], dy = P[3 * j + 1] - q[1], dz = P[3 * j + 2] - q[2];
      ids[kept] = j;
      kept += keep(j) & (dx * dx + dy * dy + dz * dz <= r2);
    }
  });
  return kept;
}

}  // namespace blendmetric
