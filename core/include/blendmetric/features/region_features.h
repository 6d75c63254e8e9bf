// Region-aware features beyond the paper: where on the face a change happens.
//
// The paper's 55 statistics pool every landmark, so a blink and a brow lowering look
// alike and a local move is drowned. These features are linear in the displacement of
// the feature region (unit-box units, divided by the rig's span scale):
//   region.<g>.shape.<k>  k = 1..kRegionModes: the displacement of region g (brow, eye,
//                         cheek, nose, jaw, mouth; see face_regions.h) in the first
//                         principal directions of the rig's targets there, scaled so that
//                         the squared differences of a region's modes sum to the mean
//                         squared vertex distance over the region: one weight on all of a
//                         region's modes is a region-restricted Euclidean distance (exact
//                         for blends of the rig; a face off the rig's span is projected);
//   region.face.shape.<k> the same over the whole feature region (a Euclidean floor);
//   region.<g>.<side>.<axis>  the mean displacement over the region's half on one side
//                         (side minus_x or plus_x; axis out = away from the midline, up =
//                         +y, fwd = +z): brows up or down, mouth corners up or out, one-
//                         sided moves;
//   region.<g>.bend.<k>, region.face.bend.<k>  the same modes as the shapes, of the
//                         displacement's Laplacian coordinates L d (L the uniform graph
//                         Laplacian of the surface: d_i minus the mean of d over i's
//                         neighbours): how the surface folds and bulges, not where it
//                         goes, so a crease, a pucker or a lid's roll counts beside a
//                         larger but smooth shift. The squared differences of a region's
//                         bend modes sum to its mean squared Laplacian-coordinate
//                         distance, divided by the bend scale.
// The span scale is the median over the rig's targets of the RMS displacement of the
// feature region at weight 1 (unit-box units), so a feature of 1 is the size of a
// typical single target on every rig; the bend scale is the same median of the RMS of
// L d. A region the rig does not have (fewer than 3 vertices) gives zeros.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/geometry/mesh.h"
#include "blendmetric/geometry/topology.h"
#include "blendmetric/rig/face_regions.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

inline constexpr int kRegionModes = 12;
inline constexpr int kNumRegionShapes = kNumRegionGroups + 1;  // the groups and the whole face
inline constexpr int kNumRegionShapeFeatures = kNumRegionShapes * kRegionModes;
inline constexpr int kNumRegionHalfFeatures = kNumRegionGroups * 2 * 3;
// The shapes and the half means: the region features before the bends were added
// (metrics learned then name these; load_metric inserts the bends after them, see
// learned_metric.cpp).
inline constexpr int kNumRegionFeaturesV2 = kNumRegionShapeFeatures + kNumRegionHalfFeatures;
inline constexpr int kNumRegionFeatures = kNumRegionFeaturesV2 + kNumRegionShapeFeatures;

// The kNumRegionFeatures names in order (shapes group by group, the half means, then the
// bends group by group).
const std::vector<std::string>& region_feature_names();
// The learning group of a region feature (its name without the mode number or side):
// "region.mouth.shape", "region.brow.up", ...; one weight per group keeps a region's
// modes a Euclidean distance and its left and right halves mirror twins.
std::string region_feature_group(const std::string& name);
bool is_region_feature(const std::string& name);

class RegionFeatures {
 public:
  // `region`: the feature region's full-mesh indices (sorted); `unit_scale`: the unit-box
  // scale applied to positions before `compute`. The rig must outlive nothing here: all
  // that is needed is copied.
  // `topology`: the edges of the feature region's surface (region-local indices), for
  // the Laplacian.
  RegionFeatures(const Rig& rig, const std::vector<int>& region, double unit_scale,
                 const MeshTopology& topology);

  // Features of a displacement of the feature region (region.size() x 3, unit-box units,
  // local order of `region`); writes kNumRegionFeatures values to `out`. Not thread-safe
  // (a scratch buffer): one object per thread, as for FeatureExtractor.
  void compute(const Positions& displacement, double* out) const;
  // d features / d weights, kNumRegionFeatures x n (constant: the features are linear).
  const Eigen::MatrixXd& jacobian() const { return jacobian_; }
  double span_scale() const { return span_scale_; }  // unit-box units
  double bend_scale() const { return bend_scale_; }  // unit-box units
  const FaceRegions& regions() const { return regions_; }

 private:
  struct Part {
    std::vector<int> local;  // indices into the region
    Eigen::MatrixXd basis;   // 3|local| x modes, already divided by sqrt(|local|) * scale
  };
  // laplacian_ = L field.
  void laplacian(const Positions& field) const;
  // The modes of one field (the displacement or its Laplacian coordinates) per part.
  void project(const std::vector<Part>& parts, const Positions& field, double* out) const;

  std::vector<Part> shapes_, bends_;      // kNumRegionShapes each
  std::vector<std::vector<int>> halves_;  // kNumRegionGroups * 2, local indices
  // The uniform Laplacian: each vertex's neighbours (compressed rows, local indices).
  std::vector<int> neighbour_offsets_, neighbours_;
  FaceRegions regions_;
  double span_scale_ = 1, bend_scale_ = 1;
  Eigen::MatrixXd jacobian_;
  mutable Eigen::VectorXd scratch_;  // one region's displacement, gathered
  mutable Positions laplacian_;      // L d of the displacement being computed
};

}  // namespace blendmetric
