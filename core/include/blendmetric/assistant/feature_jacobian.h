// The Jacobian of the 55 features with respect to the blend weights, J = dF(w)/dw, for
// gradient-based fitting (Eq. 8).
//
// Every feature is a statistic of one attribute over the landmarks, so
//   dF_(5a+s)/dw_k = sum_i d stat_s / d attr_a(i) * d attr_a(i) / dw_k,
// with the statistics' gradient in closed form (describe_gradient) and the attribute
// derivatives per landmark:
//   disp_x/y/z   exact: the blend is linear, d disp / dw_k = scale * delta_k(landmark)
//   normal_x/y/z exact: the area-weighted normal is a sum of cross products of edges,
//                bilinear in the positions; d(N/|N|) = (I - n n^T) dN / |N|
//   k_*          forward differences, one per target, of the Eq. 2 tensor at the
//                landmarks only (the positions moved along that target's delta)
//   saliency     forward differences of the whole saliency field per target (global:
//                min-max normalisation and local-maximum suppression), the costly part;
//                with the extractor's threads (FeatureOptions::threads) the targets are
//                differenced at once, one field buffer per thread (the same results)
// Attributes whose features all have zero metric weight are skipped (`attributes`),
// so the shipped default metric (displacement and normal features only) needs no
// differencing at all. With per-model normalisation the preprocessing depends on the
// weights; every feature is then differenced in full.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/features/statistics.h"

namespace blendmetric {

class FeatureJacobian {
 public:
  // `extractor` must outlive this object; its rig's targets are the columns of J.
  explicit FeatureJacobian(FeatureExtractor& extractor);

  // J (kNumFeatures x n) at `weights`; rows of attributes not in `attributes` are 0.
  // Precondition: extractor.compute(weights) was the extractor's last computation
  // (its fields are reused); with per-model normalisation the extractor is left at
  // `weights` again afterwards. `fd_step` is the forward-difference step in weight units.
  const Eigen::MatrixXd& compute(const Eigen::VectorXd& weights, const AttributeMask& attributes,
                                 double fd_step = 1e-5);

 private:
  void normal_derivatives(Eigen::MatrixXd* dn);  // dn[c]: landmarks x n

  FeatureExtractor& fx_;
  // Separate buffers for the differenced fields, one per thread (created on first use).
  std::vector<std::unique_ptr<SurfaceAnalyzer>> fd_analyzers_;
  std::vector<Positions> moved_;
  Eigen::MatrixXd jacobian_;
  Eigen::MatrixXd attribute_jacobian_[kNumAttributes];  // landmarks x n each
  StatisticsGradient stats_;
  std::vector<int> index_scratch_;
};

}  // namespace blendmetric
