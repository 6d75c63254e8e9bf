// Mesh defects counted on meshes built to have exactly one of each.
#include "blendmetric/geometry/mesh_defects.h"

#include <gtest/gtest.h>

#include "support/analytic_meshes.h"

namespace blendmetric {
namespace {

TEST(MeshDefects, AClosedSphereHasNone) {
  const Mesh s = testing::icosphere(1.0, 3);
  EXPECT_FALSE(find_mesh_defects(s.vertices, s.triangles).any());
}

TEST(MeshDefects, EachDefectIsCountedOnce) {
  // Two triangles of a flat square, consistently oriented: no defect.
  Positions v(6, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1, 2, 2, 0;
  Triangles flat(2, 3);
  flat << 0, 1, 2, 0, 2, 3;
  EXPECT_FALSE(find_mesh_defects(v, flat).any());
  // A third triangle on edge 0-2: one non-manifold edge.
  Triangles fin(3, 3);
  fin << 0, 1, 2, 0, 2, 3, 0, 2, 4;
  MeshDefects d = find_mesh_defects(v, fin);
  EXPECT_EQ(d.non_manifold_edges, 1);
  EXPECT_EQ(d.folded_triangles, 0);
  // The second triangle folded back over the first (its fourth corner inside the first):
  // the pair faces opposite ways across their shared edge.
  Positions f = v;
  f.row(3) << 0.9, 0.1, 0;
  d = find_mesh_defects(f, flat);
  EXPECT_EQ(d.folded_triangles, 2);
  EXPECT_EQ(d.non_manifold_edges, 0);
  // A triangle with two corners at one point has no area.
  Triangles degenerate(3, 3);
  degenerate << 0, 1, 2, 0, 2, 3, 1, 5, 5;
  d = find_mesh_defects(v, degenerate);
  EXPECT_EQ(d.degenerate_triangles, 1);
}

}  // namespace
}  // namespace blendmetric
