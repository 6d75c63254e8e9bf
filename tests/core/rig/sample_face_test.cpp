#include "blendmetric/rig/sample_face.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "blendmetric/geometry/spatial_grid.h"

namespace blendmetric {
namespace {

const Rig& face() {
  static const Rig rig = make_sample_face();
  return rig;
}

Positions pose(const Rig& rig, const std::string& name) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  if (name != "neutral") w[rig.target_index(name)] = 1;
  return blend(rig, w);
}

const std::vector<std::string> kTargets = {"happy", "angry", "sad", "surprised", "bored"};

// Directed edge (a, b) -> number of triangles using it in that direction.
std::map<std::pair<int, int>, int> directed_edges(const Triangles& t) {
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ++count[{t(f, k), t(f, (k + 1) % 3)}];
  }
  return count;
}

// Boundary loops as vertex sequences, following the boundary edges' direction.
std::vector<std::vector<int>> boundary_loops(const Triangles& t) {
  const auto edges = directed_edges(t);
  std::map<int, int> next;
  for (const auto& [e, n] : edges) {
    if (edges.count({e.second, e.first}) == 0) {
      EXPECT_EQ(next.count(e.first), 0u) << "vertex " << e.first << " has two boundary edges";
      next[e.first] = e.second;
    }
  }
  std::vector<std::vector<int>> loops;
  std::map<int, bool> seen;
  for (const auto& [start, unused] : next) {
    if (seen[start]) continue;
    std::vector<int> loop;
    for (int v = start; !seen[v]; v = next.at(v)) {
      seen[v] = true;
      loop.push_back(v);
    }
    loops.push_back(loop);
  }
  return loops;
}

Eigen::RowVector3d centroid(const Positions& p, const std::vector<int>& ids) {
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int i : ids) c += p.row(i);
  return c / static_cast<double>(ids.size());
}

double mean_y(const Positions& p, const std::vector<int>& ids) { return centroid(p, ids)[1]; }

// Facial landmarks and regions found from the neutral geometry alone: the boundary loops
// are the neck stump (lowest), the mouth (centred on x = 0) and the eyes (off centre).
struct Regions {
  std::vector<int> upper_lid, lower_lid;  // right eye (x > 0) lid margins
  std::vector<int> upper_lip, lower_lip;  // mouth margins
  int mouth_corner = -1;                  // right mouth corner
  std::vector<int> inner_brow, outer_brow, cheek, chin, back_of_head, neck_rim;
  double eye_width = 0, mouth_width = 0;
};

Regions find_regions(const Rig& rig) {
  const Positions& p = rig.neutral.vertices;
  Regions r;
  auto loops = boundary_loops(rig.neutral.triangles);
  EXPECT_EQ(loops.size(), 4u) << "neck, mouth and two eyes";
  if (loops.size() != 4) return r;
  std::sort(loops.begin(), loops.end(),
            [&](const auto& a, const auto& b) { return centroid(p, a)[1] < centroid(p, b)[1]; });
  r.neck_rim = loops[0];
  const std::vector<int>& mouth = loops[1];
  const std::vector<int>& eye = centroid(p, loops[2])[0] > 0 ? loops[2] : loops[3];
  EXPECT_NEAR(centroid(p, mouth)[0], 0.0, 1e-9);
  EXPECT_NEAR(centroid(p, loops[2])[1], centroid(p, loops[3])[1], 1e-9);

  // Split a slit's loop at its corners (the extreme x) into the upper and lower margin.
  auto split = [&](const std::vector<int>& loop, std::vector<int>& above, std::vector<int>& below,
                   int& corner_lo, int& corner_hi) {
    const auto by_x = [&](int a, int b) { return p(a, 0) < p(b, 0); };
    const auto lo = std::min_element(loop.begin(), loop.end(), by_x);
    corner_lo = *lo;
    corner_hi = *std::max_element(loop.begin(), loop.end(), by_x);
    std::vector<int> chain[2];
    int side = 0;
    for (size_t k = 1; k < loop.size(); ++k) {
      const int v = loop[(static_cast<size_t>(lo - loop.begin()) + k) % loop.size()];
      if (v == corner_hi) {
        side = 1;
      } else {
        chain[side].push_back(v);
      }
    }
    const bool first_up = mean_y(p, chain[0]) > mean_y(p, chain[1]);
    above = chain[first_up ? 0 : 1];
    below = chain[first_up ? 1 : 0];
  };
  int eye_lo, eye_hi, mouth_lo, mouth_hi;
  split(eye, r.upper_lid, r.lower_lid, eye_lo, eye_hi);
  split(mouth, r.upper_lip, r.lower_lip, mouth_lo, mouth_hi);
  r.mouth_corner = mouth_hi;
  r.eye_width = p(eye_hi, 0) - p(eye_lo, 0);
  r.mouth_width = p(mouth_hi, 0) - p(mouth_lo, 0);
  double eye_top = -1e9, eye_bottom = 1e9;
  for (int v : eye)
    eye_top = std::max(eye_top, p(v, 1)), eye_bottom = std::min(eye_bottom, p(v, 1));
  const double eye_mid_x = 0.5 * (p(eye_lo, 0) + p(eye_hi, 0));
  const double eye_z = p(eye_lo, 2), mouth_y = p(mouth_hi, 1), mouth_z = p(mouth_hi, 2);
  const double w = r.eye_width, wm = r.mouth_width;

  for (int v = 0; v < rig.num_vertices(); ++v) {
    const double x = p(v, 0), y = p(v, 1), z = p(v, 2);
    // Brows: a band above the eye opening, on the front of the face.
    if (z > eye_z - 0.2 * w && y > eye_top + 0.3 * w && y < eye_top + 0.7 * w) {
      if (x > p(eye_lo, 0) && x < eye_mid_x) r.inner_brow.push_back(v);
      if (x > eye_mid_x && x < p(eye_hi, 0)) r.outer_brow.push_back(v);
    }
    // Cheek: below the eye, above the mouth, lateral to the nose.
    if (x > eye_mid_x - 0.25 * w && x < p(eye_hi, 0) && y < eye_bottom - 0.3 * w &&
        y > mouth_y + 0.5 * wm && z > eye_z - 0.5 * w) {
      r.cheek.push_back(v);
    }
    // Chin: well below the mouth, near the midline, on the front.
    if (std::abs(x) < 0.25 * wm && y < mouth_y - 0.6 * wm && y > mouth_y - 0.9 * wm &&
        z > mouth_z - 0.3 * wm) {
      r.chin.push_back(v);
    }
    if (z < p.col(2).minCoeff() + 0.3 * (p.col(2).maxCoeff() - p.col(2).minCoeff())) {
      r.back_of_head.push_back(v);
    }
  }
  return r;
}

const Regions& regions() {
  static const Regions r = find_regions(face());
  return r;
}

double mean_coord(const Positions& p, const std::vector<int>& ids, int c) {
  double s = 0;
  for (int i : ids) s += p(i, c);
  return s / static_cast<double>(ids.size());
}
// Mean displacement of a region along coordinate c from the neutral to `p`.
double mean_shift(const Positions& p, const std::vector<int>& ids, int c) {
  return mean_coord(p, ids, c) - mean_coord(face().neutral.vertices, ids, c);
}
// Vertical gap between the upper and the lower margin of a slit.
double aperture(const Positions& p, const std::vector<int>& upper, const std::vector<int>& lower) {
  return mean_coord(p, upper, 1) - mean_coord(p, lower, 1);
}

double min_triangle_angle(const Positions& p, const Triangles& t) {
  double best = 180;
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p.row(t(f, k)), b = p.row(t(f, (k + 1) % 3)),
                            c = p.row(t(f, (k + 2) % 3));
      const double cosine = (b - a).normalized().dot((c - a).normalized());
      best = std::min(best, std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / M_PI);
    }
  }
  return best;
}

// True if segment pq crosses triangle abc (Moller-Trumbore).
bool segment_hits_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                           const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-18) return false;
  const Eigen::Vector3d s = p - a, qv = s.cross(e1);
  const double u = s.dot(h) / det, v = d.dot(qv) / det, t = e2.dot(qv) / det;
  return u >= 0 && v >= 0 && u + v <= 1 && t >= 0 && t <= 1;
}

// Pairs of triangles without a shared vertex whose interiors intersect.
int count_self_intersections(const Positions& p, const Triangles& t) {
  const Eigen::Index n = t.rows();
  std::vector<Eigen::AlignedBox3d> box(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < n; ++f) {
    for (int k = 0; k < 3; ++k) box[f].extend(Eigen::Vector3d(p.row(t(f, k))));
  }
  // Bucket the triangles by the grid cells their boxes overlap, then test the pairs
  // that share a cell.
  const double cell = 0.05;
  std::vector<std::pair<std::int64_t, int>> cells;
  for (Eigen::Index f = 0; f < n; ++f) {
    const Eigen::Array3i lo = (box[f].min() / cell).array().floor().cast<int>();
    const Eigen::Array3i hi = (box[f].max() / cell).array().floor().cast<int>();
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z)
          cells.emplace_back(((x + 1000LL) * 2000 + (y + 1000)) * 2000 + (z + 1000),
                             static_cast<int>(f));
  }
  std::sort(cells.begin(), cells.end());
  std::vector<std::pair<int, int>> hits;
  for (size_t begin = 0, end = 0; begin < cells.size(); begin = end) {
    while (end < cells.size() && cells[end].first == cells[begin].first) ++end;
    for (size_t i = begin; i < end; ++i) {
      for (size_t j = i + 1; j < end; ++j) {
        const int a = cells[i].second, b = cells[j].second;
        if (!box[a].intersects(box[b])) continue;
        bool shared = false;
        for (int u = 0; u < 3; ++u)
          for (int v = 0; v < 3; ++v) shared |= t(a, u) == t(b, v);
        if (shared) continue;
        bool hit = false;
        for (int e = 0; e < 3 && !hit; ++e) {
          hit = segment_hits_triangle(p.row(t(a, e)), p.row(t(a, (e + 1) % 3)), p.row(t(b, 0)),
                                      p.row(t(b, 1)), p.row(t(b, 2))) ||
                segment_hits_triangle(p.row(t(b, e)), p.row(t(b, (e + 1) % 3)), p.row(t(a, 0)),
                                      p.row(t(a, 1)), p.row(t(a, 2)));
        }
        if (hit) hits.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  }
  std::sort(hits.begin(), hits.end());
  return static_cast<int>(std::unique(hits.begin(), hits.end()) - hits.begin());
}

TEST(SampleFace, VertexCountAndNaming) {
  const Rig& rig = face();
  EXPECT_GE(rig.num_vertices(), 2000);
  EXPECT_LE(rig.num_vertices(), 4000);
  EXPECT_EQ(rig.name, "sample-face");
  EXPECT_EQ(rig.constraint, WeightConstraint::kSimplex);
  EXPECT_EQ(rig.target_names, kTargets);
  EXPECT_EQ(rig.deltas.rows(), 3 * rig.num_vertices());
  EXPECT_EQ(rig.deltas.cols(), 5);
  EXPECT_TRUE(rig.neutral.vertices.allFinite());
  EXPECT_TRUE(rig.deltas.allFinite());
  EXPECT_GT(rig.neutral.num_polygons(), 0);
  EXPECT_GE(rig.neutral.num_triangles(), rig.neutral.num_polygons());
}

TEST(SampleFace, IsDeterministic) {
  const Rig a = make_sample_face(), b = make_sample_face();
  EXPECT_TRUE(a.neutral.vertices == b.neutral.vertices);  // bit for bit
  EXPECT_TRUE(a.neutral.triangles == b.neutral.triangles);
  EXPECT_EQ(a.neutral.polygon_offsets, b.neutral.polygon_offsets);
  EXPECT_EQ(a.neutral.polygon_indices, b.neutral.polygon_indices);
  EXPECT_TRUE(a.deltas == b.deltas);
  EXPECT_EQ(a.target_names, b.target_names);
}

TEST(SampleFace, ManifoldAndConsistentlyOriented) {
  const Rig& rig = face();
  const Triangles& t = rig.neutral.triangles;
  EXPECT_GE(t.minCoeff(), 0);
  EXPECT_LT(t.maxCoeff(), rig.num_vertices());
  const auto edges = directed_edges(t);
  int boundary = 0;
  for (const auto& [e, n] : edges) {
    EXPECT_NE(e.first, e.second);
    // Once per direction: at most two triangles per edge, and neighbours agree on the
    // orientation (an interior edge is used once each way).
    EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second;
    boundary += edges.count({e.second, e.first}) == 0;
  }
  // Every vertex is used, and the boundary is the neck, the mouth and the two eyes.
  std::vector<int> used(rig.num_vertices(), 0);
  for (Eigen::Index f = 0; f < t.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[t(f, k)] = 1;
  EXPECT_EQ(std::accumulate(used.begin(), used.end(), 0), rig.num_vertices());
  const auto loops = boundary_loops(t);
  EXPECT_EQ(loops.size(), 4u);
  size_t loop_vertices = 0;
  for (const auto& l : loops) loop_vertices += l.size();
  EXPECT_EQ(static_cast<int>(loop_vertices), boundary);
  // One connected surface of genus 0 with four holes: V - E + F = 2 - 4.
  const long e_count = static_cast<long>((edges.size() + boundary) / 2);
  EXPECT_EQ(rig.num_vertices() - e_count + t.rows(), 2 - 4);
}

TEST(SampleFace, NormalsPointOutward) {
  const Rig& rig = face();
  const Regions& r = regions();
  for (const std::string& name : {std::string("neutral"), std::string("surprised")}) {
    const Positions p = pose(rig, name);
    const Triangles& t = rig.neutral.triangles;
    // Signed volume with each boundary loop capped by a fan to its centroid.
    double volume = 0;
    for (Eigen::Index f = 0; f < t.rows(); ++f) {
      volume += p.row(t(f, 0)).dot(p.row(t(f, 1)).cross(p.row(t(f, 2)))) / 6;
    }
    for (const auto& loop : boundary_loops(t)) {
      const Eigen::RowVector3d c = centroid(p, loop);
      for (size_t i = 0; i < loop.size(); ++i) {
        const Eigen::RowVector3d a = p.row(loop[i]), b = p.row(loop[(i + 1) % loop.size()]);
        volume += b.dot(a.cross(c)) / 6;  // the cap runs against the boundary direction
      }
    }
    EXPECT_GT(volume, 2.0) << name << ": a head and neck hold a few litres (cubic dm)";
    EXPECT_LT(volume, 10.0) << name;
  }
  // The forehead faces the viewer.
  const Positions& p = rig.neutral.vertices;
  const double brow_top = mean_coord(p, r.inner_brow, 1);
  int forehead = 0;
  for (Eigen::Index f = 0; f < rig.neutral.num_triangles(); ++f) {
    const Eigen::RowVector3d a = p.row(rig.neutral.triangles(f, 0)),
                             b = p.row(rig.neutral.triangles(f, 1)),
                             c = p.row(rig.neutral.triangles(f, 2));
    const Eigen::RowVector3d m = (a + b + c) / 3;
    if (std::abs(m[0]) < 0.5 * r.eye_width && m[1] > brow_top + 0.5 * r.eye_width &&
        m[1] < brow_top + 1.2 * r.eye_width && m[2] > 0) {
      ++forehead;
      EXPECT_GT((b - a).cross(c - a).normalized()[2], 0.5);
    }
  }
  EXPECT_GT(forehead, 20);
}

TEST(SampleFace, TrianglesAreWellShaped) {
  const Rig& rig = face();
  EXPECT_GT(min_triangle_angle(rig.neutral.vertices, rig.neutral.triangles), 15.0);
  for (const std::string& name : kTargets) {
    EXPECT_GT(min_triangle_angle(pose(rig, name), rig.neutral.triangles), 10.0) << name;
  }
}

TEST(SampleFace, NoSelfIntersectionsAcrossTheWeightSimplex) {
  const Rig& rig = face();
  const int n = rig.num_targets();
  std::vector<Eigen::VectorXd> weights = {Eigen::VectorXd::Zero(n),
                                          Eigen::VectorXd::Constant(n, 1.0 / n)};
  for (int a = 0; a < n; ++a) {
    weights.push_back(Eigen::VectorXd::Unit(n, a));
    for (int b = a + 1; b < n; ++b) {
      weights.push_back(0.5 * (Eigen::VectorXd::Unit(n, a) + Eigen::VectorXd::Unit(n, b)));
    }
  }
  for (const Eigen::VectorXd& w : weights) {
    EXPECT_EQ(count_self_intersections(blend(rig, w), rig.neutral.triangles), 0)
        << "weights " << w.transpose();
  }
}

TEST(SampleFace, MirrorSymmetricAboutX0) {
  const Rig& rig = face();
  const Positions& p = rig.neutral.vertices;
  const double tol = 1e-9;
  SpatialGrid grid;
  grid.build(p, 0.05);
  std::vector<int> mirror(rig.num_vertices(), -1);
  for (int i = 0; i < rig.num_vertices(); ++i) {
    const Eigen::RowVector3d q(-p(i, 0), p(i, 1), p(i, 2));
    grid.for_each_within(q, tol, [&](int j, double) { mirror[i] = j; });
    ASSERT_GE(mirror[i], 0) << "vertex " << i << " has no mirror image";
  }
  for (int i = 0; i < rig.num_vertices(); ++i) EXPECT_EQ(mirror[mirror[i]], i);
  // Every target keeps the symmetry with the same vertex pairing.
  for (const std::string& name : kTargets) {
    const Positions t = pose(rig, name);
    double worst = 0;
    for (int i = 0; i < rig.num_vertices(); ++i) {
      const int j = mirror[i];
      worst = std::max({worst, std::abs(t(i, 0) + t(j, 0)), std::abs(t(i, 1) - t(j, 1)),
                        std::abs(t(i, 2) - t(j, 2))});
    }
    EXPECT_LT(worst, tol) << name;
  }
}

TEST(SampleFace, RegionsFoundFromGeometry) {
  const Regions& r = regions();
  EXPECT_GE(r.upper_lid.size(), 4u);
  EXPECT_GE(r.lower_lid.size(), 4u);
  EXPECT_GE(r.upper_lip.size(), 6u);
  EXPECT_GE(r.lower_lip.size(), 6u);
  EXPECT_GE(r.inner_brow.size(), 6u);
  EXPECT_GE(r.outer_brow.size(), 6u);
  EXPECT_GE(r.cheek.size(), 10u);
  EXPECT_GE(r.chin.size(), 4u);
  // Human proportions (decimetres): eyes about 3 cm wide, mouth about 5 cm.
  EXPECT_NEAR(r.eye_width, 0.3, 0.08);
  EXPECT_NEAR(r.mouth_width, 0.5, 0.12);
  const Positions& p = face().neutral.vertices;
  EXPECT_NEAR(p.col(1).maxCoeff() - mean_coord(p, r.chin, 1), 2.2, 0.3);  // crown to chin
  EXPECT_NEAR(p.col(0).maxCoeff() - p.col(0).minCoeff(), 1.6, 0.3);       // head breadth
  // The lids and lips are open in the neutral.
  EXPECT_GT(aperture(p, r.upper_lid, r.lower_lid), 0.05);
  EXPECT_GT(aperture(p, r.upper_lip, r.lower_lip), 0.0);
}

TEST(SampleFace, TargetsMovePlausibleAmounts) {
  const Rig& rig = face();
  const Regions& r = regions();
  for (int k = 0; k < rig.num_targets(); ++k) {
    double largest = 0, back = 0, rim = 0;
    for (int i = 0; i < rig.num_vertices(); ++i) {
      largest = std::max(largest, rig.deltas.col(k).segment<3>(3 * i).norm());
    }
    for (int i : r.back_of_head) back = std::max(back, rig.deltas.col(k).segment<3>(3 * i).norm());
    for (int i : r.neck_rim) rim = std::max(rim, rig.deltas.col(k).segment<3>(3 * i).norm());
    // Between 3 mm and 4 cm, and nothing moves at the back of the head or the neck stump.
    EXPECT_GT(largest, 0.03) << rig.target_names[k];
    EXPECT_LT(largest, 0.4) << rig.target_names[k];
    EXPECT_LT(back, 1e-3) << rig.target_names[k];
    EXPECT_EQ(rim, 0.0) << rig.target_names[k];
  }
  // Clearly different from each other: no two deltas point the same way.
  for (int a = 0; a < rig.num_targets(); ++a) {
    for (int b = a + 1; b < rig.num_targets(); ++b) {
      const double cosine = rig.deltas.col(a).normalized().dot(rig.deltas.col(b).normalized());
      EXPECT_LT(cosine, 0.7) << rig.target_names[a] << " vs " << rig.target_names[b];
    }
  }
}

TEST(SampleFace, HappyRaisesMouthCornersAndCheeks) {
  const Positions p = pose(face(), "happy");
  const Regions& r = regions();
  const std::vector<int> corner = {r.mouth_corner};
  EXPECT_GT(mean_shift(p, corner, 1), 0.04);   // up
  EXPECT_GT(mean_shift(p, corner, 0), 0.01);   // out, towards the cheek
  EXPECT_LT(mean_shift(p, corner, 2), -0.01);  // back
  EXPECT_GT(mean_shift(p, r.cheek, 1), 0.01);
  EXPECT_GT(mean_shift(p, r.lower_lid, 1), 0.01);
  EXPECT_LT(std::abs(mean_shift(p, r.inner_brow, 1)), 0.005);
  EXPECT_LT(std::abs(mean_shift(p, r.chin, 1)), 0.005);
}

TEST(SampleFace, AngryLowersAndGathersBrowsAndPressesLips) {
  const Positions p = pose(face(), "angry");
  const Positions& n = face().neutral.vertices;
  const Regions& r = regions();
  EXPECT_LT(mean_shift(p, r.inner_brow, 1), -0.04);
  EXPECT_LT(mean_shift(p, r.outer_brow, 1), -0.01);
  EXPECT_LT(mean_shift(p, r.inner_brow, 0), -0.01);  // towards the midline (x > 0 side)
  EXPECT_LT(aperture(p, r.upper_lid, r.lower_lid), 0.7 * aperture(n, r.upper_lid, r.lower_lid));
  EXPECT_LT(aperture(p, r.upper_lip, r.lower_lip), 0.5 * aperture(n, r.upper_lip, r.lower_lip));
  EXPECT_GT(aperture(p, r.upper_lip, r.lower_lip), 0.0);  // pressed, not crossing
  EXPECT_LT(std::abs(mean_shift(p, {r.mouth_corner}, 1)), 0.005);
  EXPECT_LT(std::abs(mean_shift(p, r.chin, 1)), 0.005);
}

TEST(SampleFace, SadRaisesInnerBrowsAndLowersMouthCorners) {
  const Positions p = pose(face(), "sad");
  const Regions& r = regions();
  EXPECT_GT(mean_shift(p, r.inner_brow, 1), 0.04);
  EXPECT_LT(mean_shift(p, r.outer_brow, 1), mean_shift(p, r.inner_brow, 1) - 0.02);
  EXPECT_LT(mean_shift(p, {r.mouth_corner}, 1), -0.04);
  EXPECT_LT(std::abs(mean_shift(p, r.chin, 1)), 0.005);
}

TEST(SampleFace, SurprisedRaisesBrowsWidensLidsAndDropsJaw) {
  const Positions p = pose(face(), "surprised");
  const Positions& n = face().neutral.vertices;
  const Regions& r = regions();
  EXPECT_GT(mean_shift(p, r.inner_brow, 1), 0.05);
  EXPECT_GT(mean_shift(p, r.outer_brow, 1), 0.05);
  EXPECT_GT(aperture(p, r.upper_lid, r.lower_lid), 1.3 * aperture(n, r.upper_lid, r.lower_lid));
  EXPECT_LT(mean_shift(p, r.chin, 1), -0.15);  // the jaw drops...
  EXPECT_GT(aperture(p, r.upper_lip, r.lower_lip), aperture(n, r.upper_lip, r.lower_lip) + 0.1);
  std::vector<int> upper_lip_middle;
  for (int v : r.upper_lip) {
    if (std::abs(n(v, 0)) < 0.25 * r.mouth_width) upper_lip_middle.push_back(v);
  }
  ASSERT_GE(upper_lip_middle.size(), 2u);
  EXPECT_LT(std::abs(mean_shift(p, upper_lip_middle, 1)), 0.005);  // ...under a still upper lip
}

TEST(SampleFace, BoredHalfClosesLidsAndSlackensMouth) {
  const Positions p = pose(face(), "bored");
  const Positions& n = face().neutral.vertices;
  const Regions& r = regions();
  EXPECT_LT(mean_shift(p, r.upper_lid, 1), -0.02);
  const double open = aperture(p, r.upper_lid, r.lower_lid);
  EXPECT_LT(open, 0.65 * aperture(n, r.upper_lid, r.lower_lid));
  EXPECT_GT(open, 0.0);
  EXPECT_GT(aperture(p, r.upper_lip, r.lower_lip), aperture(n, r.upper_lip, r.lower_lip));
  EXPECT_LT(mean_shift(p, {r.mouth_corner}, 1), 0.0);
  EXPECT_LE(mean_shift(p, r.outer_brow, 1), 0.0);
  EXPECT_LT(mean_shift(p, r.cheek, 1), 0.0);
}

}  // namespace
}  // namespace blendmetric
