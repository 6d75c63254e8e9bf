// Per-vertex principal curvatures from the normal-cycle curvature tensor of
// Cohen-Steiner and Morvan, as used by Alliez et al. 2003 ("Anisotropic polygonal
// remeshing", Eq. 2):
//
//   T(v) = 1/|B| * sum over edges e of beta(e) * |e ∩ B| * ebar ebar^T
//
// B is the ball of radius r around vertex v, |B| the mesh area inside it, beta(e) the
// signed dihedral angle at e (positive on a convex edge) and ebar the unit edge
// direction. The eigenvector of T with the largest tangent eigenvalue is the direction
// of MINIMUM curvature and that eigenvalue is k_max (and vice versa); the eigenvector
// closest to the vertex normal is discarded.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "blendmetric/geometry/mesh.h"
#include "blendmetric/geometry/task_runner.h"
#include "blendmetric/geometry/topology.h"

namespace blendmetric {

struct CurvatureOptions {
  // Ball radius r of Eq. 2 in mesh units; <= 0 means radius_factor x mean edge length.
  double radius = 0.0;
  // 2.3 mean edge lengths h: ~16 vertices and ~30 triangles in the ball, a zero of the
  // hard ball's discretisation error on regular grids (why, and the measured errors:
  // docs/derivations.md, "Normal-cycle curvature: the ball radius").
  double radius_factor = 2.3;
  // When set, only these vertices are computed; the others get zero curvature and
  // frames (feature extraction needs the tensor at landmarks only). Must outlive the
  // call.
  const std::vector<int>* vertices = nullptr;
  // When set, the unit vertex normals of V as vertex_normals() computes them (N x 3),
  // e.g. already computed by the caller; otherwise they are computed here.
  const Positions* normals = nullptr;
  // When set, the vertices are split into up to runner->threads() parts computed at
  // once (the same results).
  const TaskRunner* runner = nullptr;
};

struct CurvatureField {
  Eigen::VectorXd k_min, k_max;  // per vertex, 1/length; k_min <= k_max
  Positions dir_min, dir_max;    // unit tangent principal directions
  // Extra outputs. ball_area: |B| of Eq. 2 per vertex (length^2), 0 where the ball is
  // empty. radius: the ball radius r actually used (length).
  Eigen::VectorXd ball_area;
  double radius = 0.0;
};

// Buffers reused between calls so repeated evaluation (one call per expression of a
// rig) allocates nothing once warm. Contents are an implementation detail.
struct CurvatureWorkspace {
  struct EdgeTerm {
    // [0..5] beta ebar ebar^T (xx, xy, xz, yy, yz, zz; 1/1), [6] the edge's area share
    // divided by its length (length), [7] its length (length): one 8-wide multiply-add
    // by the clipped length accumulates the edge's whole contribution.
    std::array<double, 8> w;
  };
  struct Link {  // entry i of topo.vertex_edges: the edge and its other end
    int vertex, edge;
  };
  struct VertexMark {
    double d2;                       // squared distance to the current ball's centre (length^2)
    double reach2;                   // longest incident edge, squared (length^2)
    int measured, queued, expanded;  // equal to the current ball's vertex once done
  };
  std::vector<EdgeTerm> edge_terms;
  std::vector<Link> links;
  std::vector<VertexMark> marks;
  std::vector<double> corner_areas;
  std::vector<EdgeTerm> stars;  // per vertex: half its edges' whole terms, sum |e| w(e) / 2
  std::vector<char> star_done;
  // Per call, computed when a ball first reaches them: edge terms, triangle normals and
  // corner areas (only the edges near the requested vertices are ever needed).
  std::vector<char> edge_done, triangle_done;
  std::vector<int> queue;
  Positions face_normals, vertex_normals;
  std::vector<CurvatureWorkspace> parts;  // one per part when options.runner splits the work
  int cursor = 0;                         // a part's next vertex in its range (used atomically)
};

// Principal curvatures and directions of every vertex by Eq. 2 above.
//
// Inputs:
//   V        N x 3 vertex positions (length)
//   F        T x 3 triangles, counter-clockwise seen from outside (outward normals
//            give positive curvature on convex parts; flipping F flips the signs)
//   topo     build_topology(F, N)
//   options  ball radius (length) or radius factor (see CurvatureOptions)
// Outputs:
//   out.k_min, out.k_max    N principal curvatures (1/length), k_min <= k_max
//   out.dir_min, out.dir_max N x 3 unit tangent directions of k_min and k_max, with
//                           (dir_min, dir_max, normal) right-handed
//   out.ball_area, out.radius  see CurvatureField
//
// The ball is the connected part of the mesh inside the sphere of radius r around v,
// gathered by a breadth-first walk over edges that meet the ball (so the other side
// of a thin shell is not mixed in); each edge is clipped exactly against the sphere.
// |B| splits every triangle's area over its three edges (cotangent weights, clamped to
// be non-negative on obtuse triangles) and counts the fraction of each edge inside
// the ball: exact for triangles fully inside, and sampled on the same edges as the
// numerator so the two discretisation errors cancel on the ball's rim.
// beta = 0 on boundary and non-manifold edges, on edges next to a degenerate triangle
// and where the two triangles' orientations disagree. A vertex with an empty ball
// (isolated, zero radius) gets k = 0; one with no normal also gets zero directions.
// Only the edges that the requested balls reach are evaluated (edge terms, dihedral
// angles, corner areas). A vertex inside a ball adds its star, half the whole terms of
// its edges (computed once per call), so the walk looks at the terms only of the edges
// that leave or cross the ball; the sums equal edge-by-edge ones to round-off (tested).
// Cost: O(N x edges per ball); no allocation per vertex, none at
// all once `workspace` and `out` are warm. Throws std::invalid_argument if topo has
// another vertex count, or options.normals another row count.
void normal_cycle_curvature(const Positions& V, const Triangles& F, const MeshTopology& topo,
                            const CurvatureOptions& options, CurvatureField& out);
// Same, reusing `workspace` between calls.
void normal_cycle_curvature(const Positions& V, const Triangles& F, const MeshTopology& topo,
                            const CurvatureOptions& options, CurvatureField& out,
                            CurvatureWorkspace& workspace);

// Mean length of the unique edges of topo (length); 0 for a mesh without edges.
double mean_edge_length(const Positions& V, const MeshTopology& topo);

}  // namespace blendmetric
