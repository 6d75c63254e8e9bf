#include "blendmetric/geometry/topology.h"

#include <gtest/gtest.h>

#include "support/analytic_meshes.h"

namespace blendmetric {
namespace {

TEST(Topology, ClosedIcosphereSatisfiesEuler) {
  const Mesh m = testing::icosphere(1.0, 2);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  // V - E + F = 2 for a sphere, and every edge has two triangles.
  EXPECT_EQ(m.num_vertices() - static_cast<int>(topo.edges.size()) + m.num_triangles(), 2);
  for (const auto& et : topo.edge_triangles) EXPECT_GE(et[1], 0);
}

TEST(Topology, OpenCylinderHasBoundaryEdges) {
  const Mesh m = testing::cylinder(1.0, 2.0, 16, 5);
  const MeshTopology topo = build_topology(m.triangles, m.num_vertices());
  int boundary = 0;
  for (const auto& et : topo.edge_triangles) boundary += et[1] < 0;
  EXPECT_EQ(boundary, 32);  // two rims of 16 edges
}

}  // namespace
}  // namespace blendmetric
