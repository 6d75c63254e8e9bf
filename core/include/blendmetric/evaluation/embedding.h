// Classical multidimensional scaling (Torgerson): embeds points so that Euclidean
// distances approximate a given distance matrix (paper 4.4.2, Matlab's cmdscale).
#pragma once

#include <Eigen/Core>

namespace blendmetric {

// D: symmetric M x M distances. Returns M x dims coordinates: the top `dims`
// eigenvectors of B = -1/2 J D^2 J (J the centring matrix) scaled by sqrt(eigenvalue);
// non-positive eigenvalues give zero coordinates. Signs are fixed so the largest
// absolute entry of each axis is positive (a deterministic orientation).
Eigen::MatrixXd classical_mds(const Eigen::MatrixXd& D, int dims = 2);

}  // namespace blendmetric
