// Small rigs with known deformations for tests.
#pragma once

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
