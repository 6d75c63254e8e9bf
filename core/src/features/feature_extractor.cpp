#include "blendmetric/features/feature_extractor.h"

#include "blendmetric/geometry/vertex_welding.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "blendmetric/features/statistics.h"

namespace blendmetric {
namespace {

const char* const kAttributes[] = {"disp_x", "disp_y", "disp_z", "normal_x", "normal_y", "normal_z",
                                   "k_min",  "k_max",  "k_mean", "k_gauss",  "saliency"};
const char* const kStatistics[] = {"mean", "var", "skew", "kurt", "median"};

Positions gather_rows(const Positions& p, const std::vector<int>& rows) {
  Positions out(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = p.row(rows[i]);
  return out;
}

}  // namespace

const std::vector<std::string>& feature_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const char* a : kAttributes) {
      for (const char* s : kStatistics) n.push_back(std::string(a) + "." + s);
    }
    return n;
  }();
  return names;
}

const std::vector<std::string>& all_feature_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = feature_names();
    n.insert(n.end(), region_feature_names().begin(), region_feature_names().end());
    return n;
  }();
  return names;
}

const std::vector<std::string>& feature_names(const FeatureOptions& options) {
  return options.region_features ? all_feature_names() : feature_names();
}

AttributeMask attributes_used(const Eigen::VectorXd& w) {
  AttributeMask m{};
  for (int j = 0; j < std::min<int>(kNumFeatures, static_cast<int>(w.size())); ++j) {
    if (w[j] > 0) m[static_cast<size_t>(j / kNumStatistics)] = true;
  }
  return m;
}

FeatureOptions options_for(const FeatureOptions& options, const AttributeMask& a) {
  FeatureOptions o = options;
  o.compute_curvature =
      options.compute_curvature && (a[kKMin] || a[kKMax] || a[kKMean] || a[kKGauss]);
  o.compute_saliency = options.compute_saliency && a[kSaliency];
  return o;
}

Triangles region_triangles(const Triangles& triangles, const std::vector<int>& region,
                           int num_vertices) {
  std::vector<int> local(static_cast<size_t>(num_vertices), -1);
  for (size_t i = 0; i < region.size(); ++i) local[region[i]] = static_cast<int>(i);
  std::vector<int> kept;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    if (local[triangles(t, 0)] >= 0 && local[triangles(t, 1)] >= 0 && local[triangles(t, 2)] >= 0) {
      kept.push_back(static_cast<int>(t));
    }
  }
  Triangles out(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) {
    for (int k = 0; k < 3; ++k) out(static_cast<Eigen::Index>(i), k) = local[triangles(kept[i], k)];
  }
  return out;
}

// The feature region as surface vertices: seam duplicates (Rig::surface_vertex) left out.
std::vector<int> surface_region(const Rig& rig) {
  std::vector<int> region = feature_vertices(rig);
  if (!rig.surface_vertex.empty())
    std::erase_if(region, [&](int v) { return surface_vertex_of(rig, v) != v; });
  return region;
}

FeatureExtractor::FeatureExtractor(const Rig& rig, const FeatureOptions& options,
                                   const RegionFeatures* prepared)
    : rig_(rig),
      options_(options),
      region_(surface_region(rig)),
      analyzer_(region_triangles(surface_triangles(rig), region_, rig.num_vertices()),
                static_cast<int>(region_.size())),
      runner_(options.threads) {
  transform_ = unit_box_transform(rig.neutral.vertices, rig.feature_region);
  landmarks_ = select_landmarks(rig, transform_, rig.feature_region, options.landmarks);
  std::vector<int> local(static_cast<size_t>(rig.num_vertices()), -1);
  for (size_t i = 0; i < region_.size(); ++i) local[region_[i]] = static_cast<int>(i);
  for (int l : landmarks_) {
    const int v = local[surface_vertex_of(rig, l)];
    if (v >= 0) landmark_local_.push_back(v);
  }
  neutral_region_ = gather_rows(rig.neutral.vertices, region_);
  apply_transform(transform_, neutral_region_, neutral_normalized_);
  apply_transform(unit_box_transform(neutral_region_), neutral_region_, neutral_own_normalized_);
  region_deltas_ = deltas_of(rig, region_);
  surface_options_.curvature.radius =
      options.curvature_radius_factor * mean_edge_length(neutral_normalized_, analyzer_.topology());
  surface_options_.saliency = options.saliency;
  // The k_* features need the tensor at the landmarks only (paper 3.5).
  std::sort(landmark_local_.begin(), landmark_local_.end());
  landmark_local_.erase(std::unique(landmark_local_.begin(), landmark_local_.end()),
                        landmark_local_.end());
  surface_options_.curvature.vertices = &landmark_local_;
  if (surface_options_.saliency.epsilon <= 0) {
    const Eigen::RowVector3d extent =
        neutral_normalized_.colwise().maxCoeff() - neutral_normalized_.colwise().minCoeff();
    surface_options_.saliency.epsilon = 0.003 * extent.norm();
  }
  if (runner_.threads() > 1)
    surface_options_.curvature.runner = surface_options_.saliency.runner = &runner_;
  surface_options_.compute_curvature = options.compute_curvature;
  surface_options_.compute_saliency = options.compute_saliency;
  attributes_.resize(static_cast<Eigen::Index>(landmark_local_.size()), kNumAttributes);
  if (options.region_features) {
    region_features_ = prepared ? std::make_unique<RegionFeatures>(*prepared)
                                : std::make_unique<RegionFeatures>(rig, region_, transform_.scale,
                                                                   analyzer_.topology());
  }
}

Eigen::VectorXd FeatureExtractor::compute(const Eigen::VectorXd& weights) {
  scratch_positions_.resize(neutral_region_.rows(), 3);
  Eigen::Map<Eigen::VectorXd> flat(scratch_positions_.data(), scratch_positions_.size());
  flat = Eigen::Map<const Eigen::VectorXd>(neutral_region_.data(), neutral_region_.size());
  if (weights.size() != region_deltas_.cols()) {
    throw std::invalid_argument("features: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(region_deltas_.cols()) + " targets");
  }
  // (One matrix-vector product, not a sum over the non-zero weights only: that changes the
  // blend in its last bits, enough to flip one of the 600 cross-validated predictions the
  // shipped metric records, a tie at round-off.)
  if (rig_.num_targets() > 0) {
    if (runner_.threads() > 1) {
      // Rows in parts, one per thread: each row's sum runs over the targets in the same
      // order as in one product, so the blend is bitwise the same (tested), and the
      // matrix (3 x region x targets) is read by both cores.
      const int parts = runner_.threads();
      const Eigen::Index rows = region_deltas_.rows(), step = (rows + parts - 1) / parts;
      runner_.run(parts, [&](int p) {
        const Eigen::Index first = std::min(rows, p * step), count = std::min(rows - first, step);
        flat.segment(first, count).noalias() += region_deltas_.middleRows(first, count) * weights;
      });
    } else {
      flat.noalias() += region_deltas_ * weights;
    }
  }
  return features_from_region(scratch_positions_);
}

Eigen::VectorXd FeatureExtractor::compute_positions(const Positions& positions) {
  scratch_positions_ = gather_rows(positions, region_);
  return features_from_region(scratch_positions_);
}

Eigen::VectorXd FeatureExtractor::features_from_region(const Positions& region_positions) {
  const Positions* neutral = &neutral_normalized_;
  if (options_.per_model_normalization) {
    apply_transform(unit_box_transform(region_positions), region_positions, scratch_normalized_);
    neutral = &neutral_own_normalized_;
  } else {
    apply_transform(transform_, region_positions, scratch_normalized_);
  }
  const SurfaceFields& f = analyzer_.compute(scratch_normalized_, surface_options_);

  const Eigen::Index nl = static_cast<Eigen::Index>(landmark_local_.size());
  for (Eigen::Index i = 0; i < nl; ++i) {
    const int v = landmark_local_[static_cast<size_t>(i)];
    for (int c = 0; c < 3; ++c) {
      attributes_(i, kDispX + c) = scratch_normalized_(v, c) - (*neutral)(v, c);
      attributes_(i, kNormalX + c) = f.normals(v, c);
    }
    attributes_(i, kKMin) = f.curvature.k_min[v];
    attributes_(i, kKMax) = f.curvature.k_max[v];
    attributes_(i, kKMean) = f.k_mean[v];
    attributes_(i, kKGauss) = f.k_gauss[v];
    attributes_(i, kSaliency) = options_.compute_saliency ? f.saliency[v] : 0.0;
  }
  Eigen::VectorXd out(num_features());
  for (int a = 0; a < kNumAttributes; ++a) {
    const DescriptiveStatistics s =
        describe(attributes_.col(a).data(), static_cast<size_t>(nl), &median_scratch_);
    out.segment<kNumStatistics>(kNumStatistics * a) << s.mean, s.variance, s.skewness, s.kurtosis,
        s.median;
  }
  if (region_features_) {
    displacement_ = scratch_normalized_ - *neutral;
    region_features_->compute(displacement_, out.data() + kNumFeatures);
  }
  return out;
}

}  // namespace blendmetric
