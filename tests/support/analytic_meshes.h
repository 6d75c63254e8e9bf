// Meshes of surfaces with known curvature, for tests. All are consistently oriented
// with outward normals (counter-clockwise seen from outside).
#pragma once

#include "blendmetric/geometry/mesh.h"

namespace blendmetric::testing {

// Subdivided icosahedron projected onto a sphere of `radius`; `levels` subdivisions
// (level 4: 2,562 vertices, level 5: 10,242).
Mesh icosphere(double radius, int levels);
// Open cylinder of `radius` along z over [-height/2, height/2], `around` x `along` grid.
Mesh cylinder(double radius, double height, int around, int along);
// Torus with tube centre radius R and tube radius r; `around` segments around the
// axis, `tube` segments around the tube. theta (tube angle) = 0 is the outer equator.
Mesh torus(double R, double r, int around, int tube);
// A flat square grid in z = 0 over [-half, half]^2 with `n` x `n` vertices, and a
// Gaussian bump of `height` and width `width` at the centre.
Mesh bump_plane(double half, int n, double height, double width);

}  // namespace blendmetric::testing
