// The paper's 55 descriptive features of an expression (section 3.5): five statistics
// (mean, var, skew, kurt, median) of eleven per-landmark attributes (displacement
// x/y/z from the neutral, unit normal x/y/z, k_min, k_max, k_mean, k_gauss, saliency),
// named "<attribute>.<statistic>", attribute-major.
//
// Preprocessing: by default one unit-box transform per rig, computed from the neutral's
// feature region, is applied to every expression, so displacements are true
// deformations; `per_model_normalization` applies the paper's literal per-model
// normalisation (each expression centred and scaled by its own bounding box).
// Curvature and saliency are computed on the feature region's triangles and sampled at
// the landmarks; the curvature ball radius and saliency epsilon are fixed per rig from
// the normalised neutral, so every expression is measured with the same ruler.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "blendmetric/features/landmarks.h"
#include "blendmetric/features/region_features.h"
#include "blendmetric/features/surface_fields.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct FeatureOptions {
  bool per_model_normalization = false;
  LandmarkOptions landmarks;
  // Ball radius of Eq. 2 as a multiple of the normalised neutral's mean edge length
  // (the curvature module's default, 2.3).
  double curvature_radius_factor = CurvatureOptions{}.radius_factor;
  // Saliency scales and suppression; epsilon <= 0 means 0.3% of the normalised
  // neutral region's bounding-box diagonal (the paper's epsilon).
  SaliencyOptions saliency;
  // false skips the Eq. 2 tensor (the k_* features are then 0) or saliency (the
  // saliency features are 0): for callers whose metric gives those features no weight,
  // such as the fitting assistant evaluating one expression per solver step.
  bool compute_curvature = true;
  bool compute_saliency = true;
  // Threads one expression may use (curvature split over the landmarks, the saliency
  // sigmas at once); the features are the same for any number. 1 by default: callers
  // with many expressions do better with one extractor per thread.
  int threads = 1;
  // Append the kNumRegionFeatures region-aware features (region_features.h) after the
  // paper's 55: compute() then returns kNumAllFeatures values, named all_feature_names().
  bool region_features = false;
};

// The eleven per-landmark attributes, in feature order (feature 5a+s is statistic s of
// attribute a).
enum LandmarkAttribute {
  kDispX,
  kDispY,
  kDispZ,
  kNormalX,
  kNormalY,
  kNormalZ,
  kKMin,
  kKMax,
  kKMean,
  kKGauss,
  kSaliency,
};
inline constexpr int kNumAttributes = 11;
inline constexpr int kNumStatistics = 5;

// A subset of the kNumAttributes attributes.
using AttributeMask = std::array<bool, kNumAttributes>;
// The attributes with a non-zero weight on any of their five statistics (weights: a
// metric's diagonal; entries past kNumFeatures are ignored).
AttributeMask attributes_used(const Eigen::VectorXd& feature_weights);
// `options` computing only the fields `attributes` need (no Eq. 2 tensor without k_*,
// no saliency without the saliency attribute); the other features come out 0.
FeatureOptions options_for(const FeatureOptions& options, const AttributeMask& attributes);

inline constexpr int kNumFeatures = 55;

// The 55 feature names in order.
const std::vector<std::string>& feature_names();
// The paper's 55 followed by the region features (kNumAllFeatures names).
inline constexpr int kNumAllFeatures = kNumFeatures + kNumRegionFeatures;
const std::vector<std::string>& all_feature_names();
// The names compute() returns under `options`.
const std::vector<std::string>& feature_names(const FeatureOptions& options);

class FeatureExtractor {
 public:
  // Prepares the feature region, landmarks and per-rig transform. The rig must outlive
  // the extractor. `prepared` (optional): the region features of another extractor of
  // the same rig, copied instead of set up again (the costly part of the set-up on a
  // large rig: the principal modes); options may differ in the fields and threads only.
  explicit FeatureExtractor(const Rig& rig, const FeatureOptions& options = {},
                            const RegionFeatures* prepared = nullptr);
  // Not copyable: the surface options point into the extractor's own landmark list.
  FeatureExtractor(const FeatureExtractor&) = delete;
  FeatureExtractor& operator=(const FeatureExtractor&) = delete;

  // Features of the blend of `weights` (Eq. 1): 55, or kNumAllFeatures with
  // options.region_features. Not thread-safe: one extractor per thread.
  Eigen::VectorXd compute(const Eigen::VectorXd& weights);
  // Features of a face with the rig's vertex count and order (full-mesh positions).
  Eigen::VectorXd compute_positions(const Positions& positions);

  int num_features() const { return options_.region_features ? kNumAllFeatures : kNumFeatures; }
  // The region features' set-up (regions, span scale, constant Jacobian); null unless
  // options.region_features.
  const RegionFeatures* region_features() const { return region_features_.get(); }
  const std::vector<int>& landmarks() const { return landmarks_; }  // full-mesh indices
  const std::vector<int>& region() const { return region_; }        // full-mesh indices
  const UnitBoxTransform& transform() const { return transform_; }
  // Fields of the last computation on the region's vertices (local order of region()).
  const SurfaceFields& last_fields() const { return analyzer_.fields(); }
  const SurfaceFieldOptions& surface_options() const { return surface_options_; }
  const SurfaceAnalyzer& analyzer() const { return analyzer_; }
  const FeatureOptions& options() const { return options_; }
  // The extractor's threads (options.threads), for work on its computations.
  const TaskRunner& runner() const { return runner_; }
  // Landmarks as indices into region(), sorted.
  const std::vector<int>& landmark_local() const { return landmark_local_; }
  // Region positions of the last computation after preprocessing, and the neutral's
  // under the same rule (the displacement features are their difference).
  const Positions& last_normalized() const { return scratch_normalized_; }
  const Positions& neutral_normalized() const {
    return options_.per_model_normalization ? neutral_own_normalized_ : neutral_normalized_;
  }
  // Target deltas of the region, 3R x n (row 3i+c: coordinate c of region vertex i),
  // before preprocessing.
  const Eigen::MatrixXd& region_deltas() const { return region_deltas_; }
  // The attribute values of the last computation: landmarks x kNumAttributes, row i for
  // landmark_local()[i]; the features are the statistics of its columns.
  const Eigen::MatrixXd& last_attributes() const { return attributes_; }

 private:
  Eigen::VectorXd features_from_region(const Positions& region_positions);

  const Rig& rig_;
  FeatureOptions options_;
  std::vector<int> region_;          // full-mesh indices of region vertices
  std::vector<int> landmark_local_;  // landmark indices into region_
  std::vector<int> landmarks_;
  UnitBoxTransform transform_;
  Positions neutral_region_;          // region positions, unnormalised
  Positions neutral_normalized_;      // region positions under transform_
  Positions neutral_own_normalized_;  // region positions under their own unit box
  Eigen::MatrixXd region_deltas_;     // 3R x n
  SurfaceAnalyzer analyzer_;
  TaskRunner runner_;
  SurfaceFieldOptions surface_options_;
  std::unique_ptr<RegionFeatures> region_features_;
  // Scratch buffers reused by compute().
  Positions scratch_positions_, scratch_normalized_;
  Eigen::MatrixXd attributes_;  // landmarks x kNumAttributes, column-major
  Positions displacement_;      // region displacement for the region features
  std::vector<double> median_scratch_;
};

// Triangles of `triangles` whose three vertices are all in `region` (sorted), with
// indices renumbered to positions in `region`.
Triangles region_triangles(const Triangles& triangles, const std::vector<int>& region,
                           int num_vertices);

}  // namespace blendmetric
