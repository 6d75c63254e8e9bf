// Correlation coefficients between paired samples.
#pragma once

#include <Eigen/Core>

namespace blendmetric {

// Pearson's r of x and y (same length >= 2). Returns 0 if either has zero variance.
double pearson(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
// Spearman's rho: Pearson's r of the ranks, ties given their average rank.
double spearman(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
// Ranks 1..n with ties averaged.
Eigen::VectorXd average_ranks(const Eigen::VectorXd& x);
// The strict upper triangle of a square matrix, row by row.
Eigen::VectorXd upper_triangle(const Eigen::MatrixXd& m);

}  // namespace blendmetric
