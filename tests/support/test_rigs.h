// Small rigs with known deformations for tests.
#pragma once

#include <filesystem>

#include "blendmetric/rig/rig.h"

namespace blendmetric::testing {

// An icosphere (radius 1, `levels` subdivisions) with three targets: "push_x" moves
// the x > 0.5 cap outward along x by a smooth bump of amplitude 0.2, "pull_y" moves
// the y > 0.5 cap inward by 0.1, "lift_z" translates every vertex with z > 0.8 by
// +0.05 z. Simplex constraint.
Rig sphere_rig(int levels = 3);

}  // namespace blendmetric::testing

namespace blendmetric::testing {

// An n x n height-field grid over [-1, 1]^2 (a gentle dome) with five smooth, local
// targets (Gaussian bumps and a shear at different places); for benchmarks at a chosen
// vertex count. Simplex constraint.
Rig grid_rig(int n);

}  // namespace blendmetric::testing

namespace blendmetric::testing {

// A height-field grid of n x n vertices over [-1, 1]^2 with `targets` smooth local
// bumps (Gaussians of width 0.15 on a jittered lattice, each also sliding sideways),
// for fitting benchmarks at a chosen size. Simplex constraint.
Rig many_target_grid_rig(int n, int targets);

// The same rig with every triangle split in four at its edge midpoints (a remeshed
// copy: other vertex count and triangles, the same surface and deformations); the
// feature region and explicit landmarks are carried over to the original vertices
// (and midpoints of region edges).
Rig subdivided_rig(const Rig& rig);

}  // namespace blendmetric::testing

namespace blendmetric::testing {

// Where ICT-FaceKit is: $BLENDMETRIC_ICT_FACEKIT or ../shared/ict-facekit beside the
// repository; empty if absent.
std::filesystem::path ict_facekit_path();

}  // namespace blendmetric::testing

namespace blendmetric::testing {

// The blend of `weights` with its displacement from the neutral grown by a factor rising
// linearly in x from 1 to 1 + grow across the neutral's extent: a face close to the rig's
// span that no weights reproduce (so a fit has work to do).
Positions off_span_blend(const Rig& rig, const Eigen::VectorXd& weights, double grow = 0.4);

}  // namespace blendmetric::testing
