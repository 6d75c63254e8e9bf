// Distance matrices of the paper's baselines (section 4.2) over an expression set.
// Every matrix is M x M and indexed [reference][other]; all but the dominant-target
// distance are symmetric.
#pragma once

#include "blendmetric/rig/expression_set.h"

namespace blendmetric {

// Mean vertex distance after preprocessing (see VertexDistance).
Eigen::MatrixXd euclidean_distance_matrix(const Rig& rig, const Eigen::MatrixXd& weights);
// Euclidean distance between parameter vectors (rows of `params`, e.g. blend weights).
Eigen::MatrixXd parametric_distance_matrix(const Eigen::MatrixXd& params);
// Dominant target: only the parameter in which the reference has its largest weight
// counts (first one on ties): D[ref][x] = |p_x[k*] - p_ref[k*]|, k* = argmax p_ref.
Eigen::MatrixXd dominant_target_distance_matrix(const Eigen::MatrixXd& params);
// Eq. 6 with diagonal weights `w` over feature rows: sqrt(sum_j w_j (f_x,j - f_y,j)^2).
// Uniform weights (w = 1) give the paper's uniform-weight metric.
Eigen::MatrixXd weighted_feature_distance_matrix(const Eigen::MatrixXd& features,
                                                 const Eigen::VectorXd& w);

}  // namespace blendmetric
