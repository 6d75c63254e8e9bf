#include "blendmetric/geometry/curvature.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "blendmetric/geometry/normals.h"

namespace blendmetric {
namespace {

using Vec3 = Eigen::Vector3d;
// Slots of CurvatureWorkspace::EdgeTerm::w after the six tensor entries.
constexpr int kAreaPerLength = 6, kLength = 7;

Vec3 position(const Positions& V, int i) { return V.row(i).transpose(); }

// The unit normal of triangle t (as face_normals computes it) and its area split over its
// three corners' opposite edges: corner_areas[3t + k] belongs to the edge opposite corner
// k. The split is the cotangent one, A = 1/4 sum_k cot(theta_k) |e_k|^2, with negative
// shares (the edge opposite an obtuse angle) set to zero and the rest scaled back to sum
// to A, so every share lies in [0, A] even on slivers. Computed once per call, when an
// edge of t is first needed.
void ensure_triangle_terms(const Positions& V, const Triangles& F, int t, CurvatureWorkspace& ws) {
  if (ws.triangle_done[t]) return;
  ws.triangle_done[t] = 1;
  const Vec3 p[3] = {position(V, F(t, 0)), position(V, F(t, 1)), position(V, F(t, 2))};
  const Vec3 cross = (p[1] - p[0]).cross(p[2] - p[0]);
  const double length = cross.norm();
  if (length > 0 && std::isfinite(length)) {
    ws.face_normals.row(t) = (cross / length).transpose();
  } else {
    ws.face_normals.row(t).setZero();
  }
  const double area = 0.5 * length;
  double share[3], total = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
    // 1/4 cot(theta) |opposite|^2 = (u.w) |w - u|^2 / (8 area)
    share[k] = area > 0 ? std::max(0.0, u.dot(w) * (w - u).squaredNorm() / (8 * area)) : 0;
    total += share[k];
  }
  // A sliver whose shares overflow falls back to equal thirds.
  const bool ok = total > 0 && std::isfinite(total);
  for (int k = 0; k < 3; ++k) ws.corner_areas[3 * t + k] = ok ? share[k] * area / total : area / 3;
}

// Corner of triangle t opposite edge {a, b}, and whether t runs along the edge a -> b.
struct EdgeInTriangle {
  int opposite = -1;
  bool forward = false;
};
EdgeInTriangle locate(const Triangles& F, int t, int a, int b) {
  EdgeInTriangle r;
  for (int k = 0; k < 3; ++k) {
    const int x = F(t, k), y = F(t, (k + 1) % 3);
    if (x == a && y == b) r.forward = true;
    if (x != a && x != b) r.opposite = k;
  }
  return r;
}

// The constants of Eq. 2 of edge e that do not depend on the ball (beta ebar ebar^T, the
// edge's area share per unit length, its length), computed once per call, when a ball
// first reaches the edge: the features need the tensor at a subset of the vertices, and
// only the edges near them are ever used.
// (Out of line and cold: the ball walk's loop stays small, and its accumulators stay in
// registers, when the first computation is a call.)
[[gnu::noinline, gnu::cold]] void compute_edge_term(const Positions& V, const Triangles& F,
                                                    const MeshTopology& topo, int e,
                                                    CurvatureWorkspace& ws) {
  CurvatureWorkspace::EdgeTerm& term = ws.edge_terms[e];
  ws.edge_done[e] = 1;
  const int a = topo.edges[e][0], b = topo.edges[e][1];
  const int t1 = topo.edge_triangles[e][0], t2 = topo.edge_triangles[e][1];
  const Vec3 d = position(V, b) - position(V, a);
  const double length2 = d.squaredNorm();
  term.w.fill(0);
  term.w[kLength] = std::isfinite(length2) ? std::sqrt(length2) : 0;
  const double length = term.w[kLength];
  if (length == 0) return;
  const Vec3 dir = d / length;
  double share = 0;
  ensure_triangle_terms(V, F, t1, ws);
  const EdgeInTriangle in1 = locate(F, t1, a, b);
  if (in1.opposite >= 0) share += ws.corner_areas[3 * t1 + in1.opposite];
  double beta = 0;
  if (t2 >= 0) {
    ensure_triangle_terms(V, F, t2, ws);
    const EdgeInTriangle in2 = locate(F, t2, a, b);
    if (in2.opposite >= 0) share += ws.corner_areas[3 * t2 + in2.opposite];
    // Signed angle from n1 to n2 about the edge as t1 runs along it: positive where
    // the surface turns away from n1 (convex). Orientations that disagree across the
    // edge make the angle meaningless, so it counts as a crease-free edge then.
    if (in1.forward != in2.forward) {
      const Vec3 n1 = ws.face_normals.row(t1).transpose();
      const Vec3 n2 = ws.face_normals.row(t2).transpose();
      beta = std::atan2(n1.cross(n2).dot(in1.forward ? dir : Vec3(-dir)), n1.dot(n2));
    }
  }
  term.w = {beta * dir.x() * dir.x(), beta * dir.x() * dir.y(),
            beta * dir.x() * dir.z(), beta * dir.y() * dir.y(),
            beta * dir.y() * dir.z(), beta * dir.z() * dir.z(),
            share / length,           length};
}

const CurvatureWorkspace::EdgeTerm& edge_term(const Positions& V, const Triangles& F,
                                              const MeshTopology& topo, int e,
                                              CurvatureWorkspace& ws) {
  if (!ws.edge_done[e]) compute_edge_term(V, F, topo, e, ws);
  return ws.edge_terms[e];
}

// The longest edge at vertex u, squared (computed once per call, when first needed).
[[gnu::noinline, gnu::cold]] double compute_reach2(const Positions& V, const MeshTopology& topo,
                                                   int u, CurvatureWorkspace& ws) {
  CurvatureWorkspace::VertexMark& m = ws.marks[u];
  double longest = 0;
  for (int i = topo.vertex_edge_offsets[u]; i < topo.vertex_edge_offsets[u + 1]; ++i) {
    const double length2 = (V.row(ws.links[i].vertex) - V.row(u)).squaredNorm();
    longest = std::max(longest, length2);  // (a NaN length is left out)
  }
  return m.reach2 = longest;
}

double reach2(const Positions& V, const MeshTopology& topo, int u, CurvatureWorkspace& ws) {
  const double r = ws.marks[u].reach2;
  return r >= 0 ? r : compute_reach2(V, topo, u, ws);
}

// Per call: clears the per-ball marks and the lazily computed terms, and lists per vertex
// the other ends of its edges.
void reset_terms(const Triangles& F, const MeshTopology& topo, CurvatureWorkspace& ws) {
  ws.edge_terms.resize(topo.edges.size());
  ws.edge_done.assign(topo.edges.size(), 0);
  ws.triangle_done.assign(F.rows(), 0);
  ws.face_normals.resize(F.rows(), 3);
  ws.corner_areas.resize(3 * F.rows());
  ws.marks.assign(topo.num_vertices, {0.0, -1.0, -1, -1, -1});
  ws.star_done.assign(topo.num_vertices, 0);
  ws.stars.resize(topo.num_vertices);
  ws.links.resize(topo.vertex_edges.size());
  for (int v = 0; v < topo.num_vertices; ++v) {
    for (int i = topo.vertex_edge_offsets[v]; i < topo.vertex_edge_offsets[v + 1]; ++i) {
      const int e = topo.vertex_edges[i];
      ws.links[i] = {topo.edges[e][0] == v ? topo.edges[e][1] : topo.edges[e][0], e};
    }
  }
}

// Length of the part of edge (u, w) inside the ball |x - c|^2 <= r2, from the squared
// distances du, dw of its ends to c and its length: with f = p_u - c and d = p_w - p_u,
// f.d = (dw - du - |d|^2) / 2 and the ball meets the line at s = (-f.d -+ root) / |d|^2.
double clipped_length(double du, double dw, double length, double r2) {
  const double length2 = length * length;
  const double fd = 0.5 * (dw - du - length2);
  // Both ends outside: the segment meets the ball only if its nearest point is inside.
  if (du > r2 && dw > r2 && !(-fd > 0 && -fd < length2)) return 0;
  const double disc = fd * fd - length2 * (du - r2);
  if (!(disc > 0) || !(length > 0)) return 0;
  const double root = std::sqrt(disc);
  const double s0 = std::max(0.0, -fd - root), s1 = std::min(length2, -fd + root);
  return s1 > s0 ? (s1 - s0) / length : 0;
}

// Half of the fully counted terms of vertex u's edges, sum over its edges of |e| w(e) / 2
// (computed once per call, when first needed): a ball adds it for every vertex inside,
// so an edge with both ends inside is counted whole from its two ends without being
// looked at.
const CurvatureWorkspace::EdgeTerm& star(const Positions& V, const Triangles& F,
                                         const MeshTopology& topo, int u, CurvatureWorkspace& ws) {
  CurvatureWorkspace::EdgeTerm& s = ws.stars[u];
  if (ws.star_done[u]) return s;
  ws.star_done[u] = 1;
  using Acc = Eigen::Array<double, 8, 1>;
  Acc acc = Acc::Zero();
  for (int i = topo.vertex_edge_offsets[u]; i < topo.vertex_edge_offsets[u + 1]; ++i) {
    const CurvatureWorkspace::EdgeTerm& term = edge_term(V, F, topo, ws.links[i].edge, ws);
    acc += term.w[kLength] * Eigen::Map<const Acc>(term.w.data());
  }
  Eigen::Map<Acc>(s.w.data()) = 0.5 * acc;
  return s;
}

// Sums the numerator of Eq. 2 (in `sum`: xx, xy, xz, yy, yz, zz) and |B| for the ball of
// squared radius r2 around vertex v by a breadth-first walk from v over the edges that
// meet the ball. A vertex is expanded if an edge that meets the ball reaches it and it is
// inside the ball, or outside but near enough that one of its edges could cross the ball
// with both ends outside (the segment's nearest point is within r only if d^2 < r^2 +
// |e|^2). Every expanded vertex inside adds its star (above), which counts its edges
// whole and by half; an edge from it to a vertex outside then adds (|e ∩ B| - |e| / 2)
// w(e); an edge with both ends outside adds |e ∩ B| w(e) from the first of its ends
// expanded.
double gather_ball(const Positions& V, const Triangles& F, const MeshTopology& topo, int v,
                   double r2, CurvatureWorkspace& ws, std::array<double, 6>& sum) {
  using Acc = Eigen::Array<double, 8, 1>;
  Acc acc = Acc::Zero();       // local and packed, so it lives in vector registers
  const double* P = V.data();  // row-major: vertex i at P[3i .. 3i+2]
  const double cx = P[3 * v], cy = P[3 * v + 1], cz = P[3 * v + 2];
  CurvatureWorkspace::VertexMark* mark = ws.marks.data();
  const CurvatureWorkspace::Link* links = ws.links.data();
  mark[v].measured = mark[v].queued = v;
  mark[v].d2 = 0;
  ws.queue.clear();
  ws.queue.push_back(v);
  for (size_t head = 0; head < ws.queue.size(); ++head) {
    const int u = ws.queue[head];
    mark[u].expanded = v;
    const double du = mark[u].d2;
    const bool u_inside = du <= r2;
    if (u_inside) acc += Eigen::Map<const Acc>(star(V, F, topo, u, ws).w.data());
    const CurvatureWorkspace::Link* end = links + topo.vertex_edge_offsets[u + 1];
    for (const CurvatureWorkspace::Link* l = links + topo.vertex_edge_offsets[u]; l != end; ++l) {
      CurvatureWorkspace::VertexMark& m = mark[l->vertex];
      if (m.measured != v) {
        const double* q = P + 3 * static_cast<size_t>(l->vertex);
        const double dx = q[0] - cx, dy = q[1] - cy, dz = q[2] - cz;
        m.measured = v;
        m.d2 = dx * dx + dy * dy + dz * dz;
      }
      const bool w_inside = m.d2 <= r2;
      if (w_inside) {
        // Inside to inside: in the two stars. Outside to inside: counted from the end
        // inside. Either way the edge meets the ball and leads on.
        if (m.queued != v) {
          m.queued = v;
          ws.queue.push_back(l->vertex);
        }
        continue;
      }
      // The other end is outside: the edge is counted from this end if it is inside, or
      // from the first end expanded if both are outside.
      if (!u_inside && m.expanded == v) continue;
      const CurvatureWorkspace::EdgeTerm& term = edge_term(V, F, topo, l->edge, ws);
      const double inside = clipped_length(du, m.d2, term.w[kLength], r2);
      if (!(inside > 0)) continue;
      acc += (u_inside ? inside - 0.5 * term.w[kLength] : inside) *
             Eigen::Map<const Acc>(term.w.data());
      if (m.queued != v && m.d2 < r2 + reach2(V, topo, l->vertex, ws)) {
        m.queued = v;
        ws.queue.push_back(l->vertex);
      }
    }
  }
  std::copy(acc.data(), acc.data() + 6, sum.begin());
  return acc[kAreaPerLength];
}

// Any unit tangent pair (t1, t2) with (t1, t2, n) right-handed; n unit.
void tangent_frame(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 axis = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = (axis - axis.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

// The tensor of Eq. 2 at vertex v, its principal curvatures and frame into out's row v.
void tensor_at(const Positions& V, const Triangles& F, const MeshTopology& topo,
               const Positions& normals, int v, double r2, CurvatureField& out,
               CurvatureWorkspace& ws) {
  std::array<double, 6> sum{};
  const Vec3 n = normals.row(v).transpose();
  if (n.squaredNorm() == 0) return;  // isolated or undefined: zero curvature, no frame
  const double area = r2 > 0 ? gather_ball(V, F, topo, v, r2, ws, sum) : 0;
  Vec3 t1, t2;
  tangent_frame(n, t1, t2);
  out.dir_min.row(v) = t1.transpose();
  out.dir_max.row(v) = t2.transpose();
  if (!(area > 0) || !std::isfinite(area)) return;
  out.ball_area[v] = area;
  Eigen::Matrix3d T;
  T << sum[0], sum[1], sum[2], sum[1], sum[3], sum[4], sum[2], sum[4], sum[5];
  T /= area;
  if (!T.allFinite()) return;
  // The principal curvatures are the eigenvalues of T restricted to the tangent plane of
  // n, a symmetric 2 x 2 matrix [a b; b c] in the frame (t1, t2). Unlike picking two of
  // T's three eigenvalues by how tangent their eigenvectors are, this is continuous in
  // the positions: where T's normal eigenvalue meets a tangent one (a flat direction)
  // that choice could swap and make k_min, k_max jump. The eigenvector of the larger
  // eigenvalue is the minimum-curvature direction (and vice versa); flipping the
  // orientation negates T and so gives the same frame with the roles swapped.
  const Eigen::Vector3d T1 = T * t1, T2 = T * t2;
  const double a = t1.dot(T1), b = 0.5 * (t1.dot(T2) + t2.dot(T1)), c = t2.dot(T2);
  const double half_gap = std::hypot(0.5 * (a - c), b), middle = 0.5 * (a + c);
  const double theta = 0.5 * std::atan2(2 * b, a - c);  // angle of the larger eigenvalue's axis
  const Vec3 e = std::cos(theta) * t1 + std::sin(theta) * t2;
  out.k_min[v] = middle - half_gap;
  out.k_max[v] = middle + half_gap;
  out.dir_min.row(v) = e.transpose();
  out.dir_max.row(v) = n.cross(e).transpose();
}

}  // namespace

double mean_edge_length(const Positions& V, const MeshTopology& topo) {
  if (topo.edges.empty()) return 0;
  double sum = 0;
  for (const auto& e : topo.edges) sum += (V.row(e[1]) - V.row(e[0])).norm();
  return sum / static_cast<double>(topo.edges.size());
}

void normal_cycle_curvature(const Positions& V, const Triangles& F, const MeshTopology& topo,
                            const CurvatureOptions& options, CurvatureField& out) {
  CurvatureWorkspace workspace;
  normal_cycle_curvature(V, F, topo, options, out, workspace);
}

void normal_cycle_curvature(const Positions& V, const Triangles& F, const MeshTopology& topo,
                            const CurvatureOptions& options, CurvatureField& out,
                            CurvatureWorkspace& ws) {
  const int nv = static_cast<int>(V.rows());
  if (topo.num_vertices != nv || topo.vertex_edge_offsets.size() != static_cast<size_t>(nv) + 1) {
    throw std::invalid_argument("normal_cycle_curvature: topology built for another mesh");
  }
  const double r =
      options.radius > 0 ? options.radius : options.radius_factor * mean_edge_length(V, topo);
  out.radius = r > 0 && std::isfinite(r) ? r : 0;
  const double r2 = out.radius * out.radius;
  out.k_min.setZero(nv);
  out.k_max.setZero(nv);
  out.ball_area.setZero(nv);
  out.dir_min.setZero(nv, 3);
  out.dir_max.setZero(nv, 3);

  if (options.normals && options.normals->rows() != nv) {
    throw std::invalid_argument("normal_cycle_curvature: normals for another mesh");
  }
  if (!options.normals) vertex_normals(V, F, topo, ws.vertex_normals);
  const Positions& normals = options.normals ? *options.normals : ws.vertex_normals;
  const int count = options.vertices ? static_cast<int>(options.vertices->size()) : nv;
  for (int i = 0; i < count && options.vertices; ++i) {
    const int v = (*options.vertices)[i];
    if (v < 0 || v >= nv)
      throw std::invalid_argument("normal_cycle_curvature: vertex index out of range");
  }
  // One part per thread, each with its own workspace. The list is cut into one range
  // per part, which it takes in chunks from the front; a part done with its own range
  // takes chunks of the others' (balls in dense regions take longer). Own ranges keep
  // the parts on different patches of a mesh whose vertex order is coherent, so they
  // seldom compute the same lazily computed edge terms twice; those are the same
  // whichever part computes them, so the results do not depend on the schedule.
  constexpr int kChunk = 32;
  int parts = 1;
  if (options.runner)
    parts = std::max(1, std::min(options.runner->threads(), count / (2 * kChunk)));
  if (parts > 1 && ws.parts.size() < static_cast<size_t>(parts))
    ws.parts.resize(static_cast<size_t>(parts));
  auto range_end = [&](int p) {
    return static_cast<int>(static_cast<std::int64_t>(count) * (p + 1) / parts);
  };
  auto workspace = [&](int p) -> CurvatureWorkspace& {
    return parts > 1 ? ws.parts[static_cast<size_t>(p)] : ws;
  };
  for (int p = 0; p < parts; ++p) workspace(p).cursor = p == 0 ? 0 : range_end(p - 1);
  auto part = [&](int p) {
    CurvatureWorkspace& w = workspace(p);
    reset_terms(F, topo, w);
    for (int k = 0; k < parts; ++k) {
      const int r = (p + k) % parts, end = range_end(r);
      std::atomic_ref<int> cursor(workspace(r).cursor);
      for (int first = cursor.fetch_add(kChunk); first < end; first = cursor.fetch_add(kChunk)) {
        const int last = std::min(end, first + kChunk);
        for (int i = first; i < last; ++i) {
          tensor_at(V, F, topo, normals, options.vertices ? (*options.vertices)[i] : i, r2, out, w);
        }
      }
    }
  };
  if (parts > 1) {
    options.runner->run(parts, part);
  } else {
    part(0);
  }
}

}  // namespace blendmetric
