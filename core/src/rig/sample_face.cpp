#include "blendmetric/rig/sample_face.h"

#include "blendmetric/rig/face_regions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace blendmetric {
namespace {

// How the head is made: rings of vertices around a vertical axis (a grid in azimuth and
// height, closed at the crown by rings of 9, 18 and 36 vertices and open at the neck)
// lie on a smooth base surface; facial features are smooth analytic functions that
// push the surface along rho and slide the skin over it; the eye openings and the
// mouth are rows of the grid cut open. Every target is the same generator evaluated
// with a few expression controls changed, so targets share the topology by design.
//
// All lengths below are centimetres; the output is scaled to decimetres.
constexpr double kOutputScale = 0.1;
constexpr double kPi = 3.14159265358979323846;

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
double gauss(double d, double sigma) { return std::exp(-0.5 * d * d / (sigma * sigma)); }
// Round bump of height 1 at q = 0 with support |q| < 1.
double bump(double q) { return std::abs(q) < 1 ? (1 - q * q) * (1 - q * q) : 0.0; }
double gauss2(double dx, double dy, double sx, double sy) {
  return std::exp(-0.5 * (dx * dx / (sx * sx) + dy * dy / (sy * sy)));
}
// Cubic Hermite interpolation on [0, 1].
double hermite(double p0, double p1, double m0, double m1, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 +
         (t3 - t2) * m1;
}

// ---- Base shape -------------------------------------------------------------------
// The surface is a union of meridian curves (rho, y) in the half-planes at azimuth phi
// around the vertical axis x = 0, z = kAxisZ (phi = 0 looks along +z, phi > 0 is +x).
// Each meridian is simple and stays off the axis, so the base surface is embedded.
// Meridian pieces: 1) crown to cheekbone level, a superellipse arc; 2) down to the jaw
// line, rho a Hermite function of y; 3) under the jaw to the top of the neck, a planar
// Hermite curve; 4) the neck, straight down to the open stump.
constexpr double kAxisZ = -0.5;
constexpr double kYc = 0.5;         // end of piece 1 (widest level of the skull)
constexpr double kAy = 11.0;        // crown at kYc + kAy
constexpr double kAx = 7.5;         // half width of the skull
constexpr double kAzFront = 9.0;    // axis to forehead
constexpr double kAzBack = 10.3;    // axis to back of the head
constexpr double kMeridianP = 2.5;  // superellipse exponent of the crown profile
constexpr double kNeckBottom = -17.5;

// Horizontal cross-section of the skull: a superellipse, egg-shaped front to back.
double skull_radius(double phi) {
  const double s = std::abs(std::sin(phi)), c = std::cos(phi);
  const double az = c > 0 ? kAzFront : kAzBack;
  const double p = 2.3;
  return std::pow(std::pow(s / kAx, p) + std::pow(std::abs(c) / az, p), -1.0 / p);
}
// Jaw line (end of piece 2): chin at the front, jaw angles at the sides, nape behind.
double jaw_y(double c) { return -8.0 - 0.4 * c - 2.4 * c * c; }
// The jaw line is level across the chin, so that the rows of the face (which follow it)
// are level across the mouth: cos(phi) flattened to 1 for |phi| < 25 degrees.
double level_cos(double phi) {
  const double a = std::abs(phi), a0 = 25 * kPi / 180;
  return a < a0 ? 1.0 : std::cos((a - a0) * kPi / (kPi - a0));
}
double jaw_rho(double c) { return 5.7 + 1.05 * c + 1.85 * c * c; }
double jaw_slope(double c) { return -3.5 - 1.0 * c + 1.5 * c * c; }  // d rho / dt at t = 1
// Top of the neck (end of piece 3); the neck is a circle of radius 5 centred 1 behind
// the axis.
double neck_y(double c) { return -10.5 + 0.2 * c - 2.3 * c * c; }
double neck_rho(double phi) {
  const double e = 1.0, r = 5.0, s = std::sin(phi), c = std::cos(phi);
  return -c * e + std::sqrt(r * r - s * s * e * e);
}

struct Meridian {
  double rho, y;
};

// Pieces 1 and 2 are graphs rho(y); this evaluates them at any height above the jaw.
// `skull_r` is skull_radius(phi).
double face_rho(double phi, double y, double skull_r) {
  if (y >= kYc) {
    const double u = std::min((y - kYc) / kAy, 1.0);
    return skull_r * std::pow(std::max(0.0, 1 - std::pow(u, kMeridianP)), 1 / kMeridianP);
  }
  const double c = std::cos(phi);
  const double t = (y - kYc) / (jaw_y(level_cos(phi)) - kYc);
  return hermite(skull_r, jaw_rho(c), 0.0, jaw_slope(c), t);
}

enum class Piece { kSkull, kFace, kUnderJaw, kNeck };

Meridian base_meridian(Piece piece, double param, double phi) {
  const double c = std::cos(phi);
  switch (piece) {
    case Piece::kSkull:  // param: polar angle theta
      return {skull_radius(phi) * std::pow(std::sin(param), 2 / kMeridianP),
              kYc + kAy * std::pow(std::cos(param), 2 / kMeridianP)};
    case Piece::kFace: {  // param: t in [0, 1] from kYc to the jaw line
      const double y = kYc + (jaw_y(level_cos(phi)) - kYc) * param;
      return {face_rho(phi, y, skull_radius(phi)), y};
    }
    case Piece::kUnderJaw: {  // param: t in [0, 1] from the jaw line to the neck
      // Leaves the jaw line along piece 2's tangent and enters the neck vertically.
      const Meridian p0{jaw_rho(c), jaw_y(level_cos(phi))}, p1{neck_rho(phi), neck_y(c)};
      const double dy = p0.y - kYc, ds = jaw_slope(c);
      const double chord = std::hypot(p1.rho - p0.rho, p1.y - p0.y);
      const double k0 = chord / std::hypot(ds, dy), k1 = 0.8 * chord;
      return {hermite(p0.rho, p1.rho, ds * k0, 0.0, param),
              hermite(p0.y, p1.y, dy * k0, -k1, param)};
    }
    case Piece::kNeck:  // param: t in [0, 1] from the neck top to the stump
      return {neck_rho(phi), neck_y(c) + (kNeckBottom - neck_y(c)) * param};
  }
  return {0, 0};
}

// ---- Grid layout ------------------------------------------------------------------
struct Ring {
  Piece piece;
  double param;       // meridian parameter at the front
  double param_back;  // and at the back, where the rows are spread evenly
  int n;              // vertices around
  double warp;        // column crowding towards the face, 0 = uniform
};
// Rows crowd where the face needs detail; behind the ears they relax to an even spacing
// so that the back of the head keeps well-shaped triangles.
double ring_param(const Ring& r, double phi) {
  const double b = smoothstep(1.0, 2.2, std::abs(phi));
  return r.param + (r.param_back - r.param) * b;
}

// Azimuth of column i of n: symmetric (column n - i mirrors column i), denser at the
// front by `warp`.
double column_phi(int i, int n, double warp) {
  const bool left = 2 * i > n;
  const double u = (left ? n - i : i) / (0.5 * n);
  const double phi = kPi * u - warp * std::sin(kPi * u);
  return left ? -phi : phi;
}

constexpr double kFaceWarp = 0.28;
constexpr double kEyeY = 2.0;     // the eye slits lie on this ring
constexpr double kMouthY = -6.0;  // the mouth slit lies on this ring (at the front)
constexpr double kEyeCentreX = 3.2;
constexpr double kEyeHalfWidth = 1.5;
constexpr double kMouthHalfWidth = 2.5;

std::vector<Ring> make_rings() {
  std::vector<Ring> rings;
  // Crown: rings by polar angle with 9, 18, 36 vertices, then 72 from the forehead down.
  const int crown_n[] = {9, 18, 18, 36, 36, 36, 36};
  for (int k = 0; k < 7; ++k) {
    const double theta = 0.1 * (k + 1);
    rings.push_back({Piece::kSkull, theta, theta, crown_n[k], kFaceWarp * (k + 1) / 8.0});
  }
  // Face rows by height at the front: (end height, number of intervals) per segment,
  // denser around the eyes, the nose base and the mouth.
  auto skull_theta = [](double y) {
    return std::acos(std::pow(std::clamp((y - kYc) / kAy, 0.0, 1.0), kMeridianP / 2));
  };
  auto add_rows = [&rings](Piece piece, double y_begin, double y_end,
                           std::initializer_list<std::pair<double, int>> segments, auto to_param) {
    int total = 0;
    for (const auto& seg : segments) total += seg.second;
    double y0 = y_begin;
    int k = 0;
    for (const auto& [y1, count] : segments) {
      for (int i = 1; i <= count; ++i) {
        const double y = y0 + (y1 - y0) * i / count;
        const double y_even = y_begin + (y_end - y_begin) * ++k / total;
        rings.push_back({piece, to_param(y), to_param(y_even), 72, kFaceWarp});
      }
      y0 = y1;
    }
  };
  const double y_top = base_meridian(Piece::kSkull, 0.8, 0.0).y;
  rings.push_back({Piece::kSkull, 0.8, 0.8, 72, kFaceWarp});
  add_rows(Piece::kSkull, y_top, kYc, {{4.6, 5}, {kEyeY, 6}, {kYc, 4}}, skull_theta);
  const double jaw_front = jaw_y(1.0);
  add_rows(Piece::kFace, kYc, jaw_front,
           {{-2.2, 4}, {-4.0, 6}, {kMouthY, 7}, {-8.2, 7}, {jaw_front, 3}},
           [jaw_front](double y) { return (y - kYc) / (jaw_front - kYc); });
  // Under the jaw: halve to 36 around and relax the crowding towards the neck.
  for (int k = 1; k <= 5; ++k) {
    rings.push_back({Piece::kUnderJaw, k / 6.0, k / 6.0, 36, kFaceWarp * (1 - k / 14.0)});
  }
  for (int k = 0; k <= 8; ++k) {
    rings.push_back({Piece::kNeck, k / 8.0, k / 8.0, 36, kFaceWarp * (1 - (k + 6) / 14.0)});
  }
  return rings;
}

// ---- Expressions ------------------------------------------------------------------
// Controls of the procedural face, in centimetres (jaw in radians). The neutral face is
// all zeros; each target sets a few.
struct Expression {
  double brow_inner = 0, brow_outer = 0;                  // raise (+) or lower (-) the brows
  double brow_in = 0;                                     // pull the brows towards the midline
  double upper_lid = 0;                                   // open (+) or close (-) the upper lids
  double lower_lid = 0;                                   // raise (+) the lower lids
  double cheek = 0;                                       // raise and puff the cheeks
  double corner_up = 0, corner_out = 0, corner_back = 0;  // mouth corners
  double lip_press = 0;                                   // press and thin the lips
  double lower_lip = 0;                                   // lower lip out and down
  double jaw = 0;                                         // jaw opening angle
  double droop = 0;                                       // sag of cheeks and brows
};

struct VertexInfo {
  int ring;
  double phi;
  bool lower_margin;   // a duplicated slit vertex on the lower side of the cut
  Meridian base{};     // position on the base surface (filled in once the rings are cut)
  double skull_r = 0;  // skull_radius(phi)
};

// Which side of a slit a vertex lies on.
struct Slit {
  int ring;
  double x_lo, x_hi;  // |x| of the two corners (x_lo = -x_hi for the mouth)
};
bool above(const VertexInfo& v, const Slit& s) {
  return v.ring < s.ring || (v.ring == s.ring && !v.lower_margin);
}
// Opening profile across a slit: 1 in the middle, 0 at and beyond the corners.
double slit_profile(double x, const Slit& s) {
  const double u = (x - s.x_lo) / (s.x_hi - s.x_lo);
  return u <= 0 || u >= 1 ? 0.0 : 4 * u * (1 - u);
}

class FaceBuilder {
 public:
  FaceBuilder() : rings_(make_rings()) { build_topology(); }

  Positions evaluate(const Expression& e) const;
  Mesh mesh_with(const Positions& p) const {
    Mesh m;
    m.vertices = p;
    m.polygon_offsets = offsets_;
    m.polygon_indices = indices_;
    triangulate_polygons(m);
    return m;
  }

 private:
  void build_topology();
  Eigen::RowVector3d vertex_position(const VertexInfo& v, const Expression& e) const;

  std::vector<Ring> rings_;
  std::vector<VertexInfo> info_;
  std::vector<int> mirror_;
  std::vector<int> offsets_{0}, indices_;
  Slit eye_{}, mouth_{};
};

void FaceBuilder::build_topology() {
  // Vertex 0 is the crown pole, then the rings top to bottom.
  info_.push_back({-1, 0.0, false});
  mirror_.push_back(0);
  std::vector<int> ring_start;
  int eye_ring = -1, mouth_ring = -1;
  for (int j = 0; j < static_cast<int>(rings_.size()); ++j) {
    const Ring& r = rings_[j];
    ring_start.push_back(static_cast<int>(info_.size()));
    for (int i = 0; i < r.n; ++i) {
      info_.push_back({j, column_phi(i, r.n, r.warp), false});
      mirror_.push_back(ring_start[j] + (r.n - i) % r.n);
    }
    const Meridian front = base_meridian(r.piece, ring_param(r, 0.0), 0.0);
    if (r.n == 72 && std::abs(front.y - kEyeY) < 1e-9) eye_ring = j;
    if (r.n == 72 && std::abs(front.y - kMouthY) < 1e-9) mouth_ring = j;
  }
  auto id = [&](int j, int i) {
    return ring_start[j] + (i % rings_[j].n + rings_[j].n) % rings_[j].n;
  };
  auto base_x = [&](int j, int i) {
    const double phi = info_[id(j, i)].phi;
    return base_meridian(rings_[j].piece, ring_param(rings_[j], phi), phi).rho * std::sin(phi);
  };
  auto nearest_column = [&](int j, double x) {
    int best = 0;
    for (int i = 1; 4 * i < rings_[j].n; ++i) {  // front quarter, 0 <= phi < pi / 2
      if (std::abs(base_x(j, i) - x) < std::abs(base_x(j, best) - x)) best = i;
    }
    return best;
  };
  // Cut the slits: duplicate the interior vertices of each cut; the copies belong to the
  // triangles below the cut (the lower lid or lip).
  std::map<int, int> lower_copy;
  auto cut = [&](int j, int i0, int i1) {  // interior columns i0 < i < i1 (may wrap)
    for (int i = i0 + 1; i < i1; ++i) {
      const int v = id(j, i);
      lower_copy[v] = static_cast<int>(info_.size());
      info_.push_back({j, info_[v].phi, true});
      mirror_.push_back(-1);
    }
  };
  const int e0 = nearest_column(eye_ring, kEyeCentreX - kEyeHalfWidth);
  const int e1 = nearest_column(eye_ring, kEyeCentreX + kEyeHalfWidth);
  const int n = rings_[eye_ring].n;
  cut(eye_ring, e0, e1);
  cut(eye_ring, n - e1, n - e0);
  const int m1 = nearest_column(mouth_ring, kMouthHalfWidth);
  cut(mouth_ring, -m1, m1);
  for (const auto& [v, copy] : lower_copy) mirror_[copy] = lower_copy.at(mirror_[v]);
  eye_ = {eye_ring, base_x(eye_ring, e0), base_x(eye_ring, e1)};
  mouth_ = {mouth_ring, -base_x(mouth_ring, m1), base_x(mouth_ring, m1)};

  for (VertexInfo& v : info_) {
    if (v.ring < 0) continue;
    v.base = base_meridian(rings_[v.ring].piece, ring_param(rings_[v.ring], v.phi), v.phi);
    v.skull_r = skull_radius(v.phi);
  }
  Positions neutral(static_cast<Eigen::Index>(info_.size()), 3);
  for (size_t v = 0; v < info_.size(); ++v) {
    neutral.row(static_cast<Eigen::Index>(v)) = vertex_position(info_[v], Expression{});
  }
  auto below_id = [&](int j, int i) {
    const int v = id(j, i);
    const auto it = lower_copy.find(v);
    return it == lower_copy.end() ? v : it->second;
  };
  auto add = [&](std::initializer_list<int> poly) {
    indices_.insert(indices_.end(), poly.begin(), poly.end());
    offsets_.push_back(static_cast<int>(indices_.size()));
  };
  // Pole fan.
  for (int i = 0; i < rings_[0].n; ++i) add({0, id(0, i), id(0, i + 1)});
  for (int j = 0; j + 1 < static_cast<int>(rings_.size()); ++j) {
    const int na = rings_[j].n, nb = rings_[j + 1].n;
    if (na == nb) {
      // Quads, split along the shorter diagonal of the neutral face on the right half
      // and along the mirrored one on the left (the fan starts at each polygon's first
      // index).
      for (int i = 0; i < na; ++i) {
        const int a0 = below_id(j, i), a1 = below_id(j, i + 1);
        const int b0 = id(j + 1, i), b1 = id(j + 1, i + 1);
        const bool right = 2 * i < na;
        const int k = right ? i : na - 1 - i;  // the right-half quad this one mirrors
        const bool falling = (neutral.row(below_id(j, k)) - neutral.row(id(j + 1, k + 1))).norm() <=
                             (neutral.row(below_id(j, k + 1)) - neutral.row(id(j + 1, k))).norm();
        if (falling == right) {
          add({a0, b0, b1, a1});
        } else {
          add({b0, b1, a1, a0});
        }
      }
    } else if (nb == 2 * na) {  // finer below: three triangles per coarse edge
      for (int i = 0; i < na; ++i) {
        const int a0 = below_id(j, i), a1 = below_id(j, i + 1);
        const int b0 = id(j + 1, 2 * i), bm = id(j + 1, 2 * i + 1), b1 = id(j + 1, 2 * i + 2);
        add({a0, b0, bm});
        add({a0, bm, a1});
        add({a1, bm, b1});
      }
    } else {  // na == 2 nb: coarser below
      for (int i = 0; i < nb; ++i) {
        const int a0 = below_id(j, 2 * i), am = below_id(j, 2 * i + 1);
        const int a1 = below_id(j, 2 * i + 2), b0 = id(j + 1, i), b1 = id(j + 1, i + 1);
        add({a0, b0, am});
        add({am, b0, b1});
        add({am, b1, a1});
      }
    }
  }
}

Eigen::RowVector3d FaceBuilder::vertex_position(const VertexInfo& v, const Expression& e) const {
  if (v.ring < 0) return Eigen::RowVector3d(0.0, kYc + kAy, kAxisZ) * kOutputScale;
  const Ring& ring = rings_[v.ring];
  const Meridian m0 = v.base;
  // Material coordinates: where this point of skin sits on the base surface.
  const double x0 = m0.rho * std::sin(v.phi), y0 = m0.y;
  const double ax = std::abs(x0), sx = x0 < 0 ? -1.0 : 1.0;
  // Pieces 1 and 2 are where the skin slides; facial features fade out behind the ears.
  const bool face_piece = ring.piece == Piece::kSkull || ring.piece == Piece::kFace;
  const double front = smoothstep(-0.1, 0.25, std::cos(v.phi));
  // Opening profiles of the slits (zero on the back of the head, where |x| is small too).
  const bool facing = std::cos(v.phi) > 0;
  const double pe = facing ? slit_profile(ax, eye_) : 0.0;
  const double pm = facing ? slit_profile(x0, mouth_) : 0.0;

  // -- Skin sliding over the skull: displacement (dx, dy) in the front view.
  double dx = 0, dy = 0;
  if (face_piece) {
    // Eye opening, upper and lower lids.
    const double ue = (ax - eye_.x_lo) / (eye_.x_hi - eye_.x_lo);
    if (above(v, eye_)) {
      const double open = 0.55 + e.upper_lid;
      dy += open * pe * (1 + 0.3 * (0.5 - ue)) * (1 - smoothstep(0.0, 1.7, y0 - kEyeY));
    } else {
      const double open = 0.35 - e.lower_lid;
      dy -= open * pe * (1 - 0.3 * (0.5 - ue)) * (1 - smoothstep(0.0, 1.3, kEyeY - y0));
    }
    // Brows: inner and outer raise, pull towards the midline.
    const double vb = smoothstep(kEyeY + 0.3, 3.7, y0) * (1 - smoothstep(4.2, 8.0, y0));
    const double wx = 1 - smoothstep(4.8, 6.8, ax);
    const double wi = 1 - smoothstep(0.8, 4.8, ax);
    dy += ((e.brow_inner - 0.3 * e.droop) * wi + (e.brow_outer - e.droop) * (1 - wi)) * wx * vb;
    dx -= sx * e.brow_in * smoothstep(0.0, 1.4, ax) * wx * vb;
    // Cheeks.
    const double gc = gauss2(ax - 3.9, y0 + 1.6, 1.6, 1.4);
    dy += (0.5 * e.cheek - 0.3 * e.droop) * gc;
    // Mouth corners drag the lips around them.
    const double gk = gauss2(ax - mouth_.x_hi, y0 - kMouthY, 1.1, 1.2);
    dy += e.corner_up * gk;
    dx += sx * e.corner_out * gk;
    // Mouth opening (the lips part slightly in the neutral) and pressing.
    if (above(v, mouth_)) {
      const double d = y0 - kMouthY;
      dy += (0.08 - 0.07 * e.lip_press) * pm * (1 - smoothstep(0.0, 1.2, d));
      dy -= 0.18 * e.lip_press * pm * smoothstep(0.0, 0.5, d) * (1 - smoothstep(0.5, 1.5, d));
    } else {
      const double d = kMouthY - y0;
      dy -= (0.08 - 0.07 * e.lip_press + 0.15 * e.lower_lip) * pm * (1 - smoothstep(0.0, 1.2, d));
      dy += 0.18 * e.lip_press * pm * smoothstep(0.0, 0.5, d) * (1 - smoothstep(0.5, 1.5, d));
    }
    dx *= front;
    dy *= front;
  }
  const double phi = v.phi + (dx == 0 ? 0.0 : dx / std::max(m0.rho * std::cos(v.phi), 1.0));
  const double y = y0 + dy;
  const double x1 = x0 + dx, ax1 = std::abs(x1);

  // -- Relief along rho: skin features move with the skin (material coordinates), the
  // eyeball stays where it is (deformed coordinates) so the lids slide over it.
  double d = 0;
  // Brow ridge and forehead.
  d += 0.45 * gauss(y0 - 3.75, 0.6) * (1 - smoothstep(4.5, 6.8, ax));
  d += 0.4 * gauss2(ax - 3.1, y0 - 3.75, 1.5, 0.4);
  // Upper lid crease; skin bunching between brows that are pulled together.
  d -= 0.18 * pe * gauss(y0 - kEyeY - 0.75, 0.2);
  d += 0.5 * e.brow_in * gauss2(ax - 0.8, y0 - 3.2, 0.45, 0.6);
  // Nose: dorsum from the nasion to the tip, tip, alae.
  {
    const double t = std::clamp((2.8 - y0) / 5.0, 0.0, 1.0);
    const double ridge = (0.3 + 1.4 * std::pow(t, 1.2)) * (1 - smoothstep(2.6, 4.0, y0)) *
                         (1 - smoothstep(-1.6, -3.7, y0));
    d += ridge * gauss(x0, 0.7 + 0.25 * t);
    d += 0.95 * gauss2(x0, y0 + 2.25, 0.85, 0.8);
    d -= 0.25 * gauss2(x0, y0 - 2.7, 0.9, 0.5);
    d += 0.75 * gauss2(ax - 1.4, y0 + 2.9, 0.55, 0.5);
  }
  // Cheekbones, cheeks and the nasolabial fold from the nose wing to the mouth corner,
  // which a smile deepens.
  d += 0.5 * gauss2(ax - 4.8, y0 + 0.2, 1.5, 1.1);
  {
    const Eigen::Vector2d a(1.9, -3.1), b(mouth_.x_hi + 0.5, kMouthY - 0.4), q(ax, y0);
    const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    const double dist = (q - a - t * (b - a)).norm();
    d -= (0.05 + 0.2 * e.cheek) * gauss(dist, 0.4) * std::sin(kPi * std::min(1.0, 0.15 + t));
  }
  d += (0.3 + 0.45 * e.cheek - 0.1 * e.droop) * gauss2(ax - 3.9, y0 + 1.6, 1.6, 1.4);
  // Muzzle, lips, mentolabial fold, chin.
  d += 0.9 * gauss2(x0, y0 + 5.6, 2.6, 2.2);
  {
    const double w = std::pow(pm, 0.6) * (1 - 0.5 * e.lip_press);
    if (face_piece && above(v, mouth_)) {
      d += 0.6 * w * bump((y0 - kMouthY - 0.25) / 0.7);
    } else if (face_piece) {
      d += (0.65 + 0.2 * e.lower_lip) * w * bump((kMouthY - y0 - 0.3) / 0.85);
    }
    if (v.ring == mouth_.ring) d -= 0.12 * pm;  // the lips curl in at the mouth line
  }
  d -= 0.3 * gauss2(x0, y0 + 7.9, 2.0, 0.5);
  d += 0.7 * gauss2(x0, y0 + 9.7, 1.8, 1.1);
  d -= e.corner_back * gauss2(ax - mouth_.x_hi, y0 - kMouthY, 1.1, 1.2);
  // Eye sockets, eyeballs under the lids (deformed coordinates), tucked lid margins.
  d -= 1.2 * gauss2(ax1 - 3.2, y - 2.4, 1.6, 1.1);
  {
    const double q2 = (std::pow(ax1 - kEyeCentreX, 2) + std::pow(y - kEyeY, 2)) / (1.5 * 1.5);
    if (q2 < 1) d += 0.95 * (1 - q2) * (1 - q2);
    if (v.ring == eye_.ring) d -= 0.25 * pe;
  }
  // Temples.
  d -= 0.35 * gauss2(ax1 - 6.4, y - 4.0, 1.2, 1.5);

  d *= front;
  // Ears: a rim around a hollow, tilted back, on the sides behind the jaw hinge.
  if (ax > 4.0) {
    const double ey = y0 - 0.3, ez = m0.rho * std::cos(v.phi) + kAxisZ + 1.6;
    const double u = 0.97 * ey + 0.26 * ez, w = -0.26 * ey + 0.97 * ez;
    const double ear = 1.3 * gauss2(u, w, 2.0, 1.1) - 0.45 * gauss2(u + 0.3, w - 0.15, 0.9, 0.45);
    d += ear * smoothstep(4.0, 6.0, ax);
  }
  double rho = m0.rho + d;
  if (face_piece && (dx != 0 || dy != 0)) {
    rho = face_rho(phi, y, dx == 0 ? v.skull_r : skull_radius(phi)) + d;
  }
  Eigen::RowVector3d p(rho * std::sin(phi), y, kAxisZ + rho * std::cos(phi));

  // -- Jaw rotation about the hinge in front of the ears.
  if (e.jaw != 0) {
    double s = 0;
    const double wa = 1 - smoothstep(0.7, 1.8, std::abs(v.phi));
    if (face_piece) {
      s = (1 - smoothstep(kMouthY - 2.0, kMouthY + 1.0, y0)) * wa;
      const double q = above(v, mouth_) ? 1 - smoothstep(0.0, 2.0, y0 - kMouthY)
                                        : 1 - smoothstep(0.0, 2.0, kMouthY - y0);
      s = above(v, mouth_) ? s * (1 - pm * q) : s + (1 - s) * pm * q;
    } else if (ring.piece == Piece::kUnderJaw) {
      s = wa * (1 - smoothstep(-0.1, 1.0, ring_param(ring, v.phi)));
    }
    if (s > 0) {
      const double a = e.jaw * s, hy = -0.5, hz = -1.0;
      const double ry = p[1] - hy, rz = p[2] - hz;
      p[1] = hy + ry * std::cos(a) - rz * std::sin(a);
      p[2] = hz + ry * std::sin(a) + rz * std::cos(a);
    }
  }
  return p * kOutputScale;
}

Positions FaceBuilder::evaluate(const Expression& e) const {
  Positions p(static_cast<Eigen::Index>(info_.size()), 3);
  for (size_t i = 0; i < info_.size(); ++i) {
    p.row(static_cast<Eigen::Index>(i)) = vertex_position(info_[i], e);
  }
  // Exact mirror symmetry: the left half copies the right half.
  for (size_t i = 0; i < info_.size(); ++i) {
    const auto a = static_cast<Eigen::Index>(i), b = static_cast<Eigen::Index>(mirror_[i]);
    if (a == b) {
      p(a, 0) = 0;
    } else if (p(a, 0) > 0 || (p(a, 0) == 0 && a < b)) {
      p.row(b) << -p(a, 0), p(a, 1), p(a, 2);
    }
  }
  return p;
}

}  // namespace

Rig make_sample_face() {
  const FaceBuilder face;
  Rig rig;
  rig.name = "sample-face";
  rig.constraint = WeightConstraint::kSimplex;
  rig.neutral = face.mesh_with(face.evaluate({}));

  Expression happy;
  happy.corner_up = 0.8;
  happy.corner_out = 0.4;
  happy.corner_back = 0.45;
  happy.cheek = 1.0;
  happy.lower_lid = 0.25;

  Expression angry;
  angry.brow_inner = -0.75;
  angry.brow_outer = -0.2;
  angry.brow_in = 0.4;
  angry.upper_lid = -0.2;
  angry.lower_lid = 0.15;
  angry.lip_press = 1.0;

  Expression sad;
  sad.brow_inner = 0.8;
  sad.brow_outer = -0.15;
  sad.brow_in = 0.15;
  sad.upper_lid = -0.15;
  sad.corner_up = -0.7;
  sad.lower_lip = 0.4;

  Expression surprised;
  surprised.brow_inner = 0.9;
  surprised.brow_outer = 0.8;
  surprised.upper_lid = 0.3;
  surprised.lower_lid = -0.1;
  surprised.corner_out = -0.2;
  surprised.jaw = 0.17;

  Expression bored;
  bored.upper_lid = -0.5;
  bored.lower_lip = 0.8;
  bored.corner_up = -0.25;
  bored.jaw = 0.02;
  bored.droop = 0.35;

  const std::pair<const char*, Expression> targets[] = {
      {"happy", happy}, {"angry", angry}, {"sad", sad}, {"surprised", surprised}, {"bored", bored}};
  for (const auto& [name, e] : targets) add_target(rig, name, face.evaluate(e));

  // The face's own regions (face_regions.h), from what each group of controls moves,
  // so region-aware metrics see brows, lids, cheeks, jaw and mouth here as on an ARKit rig.
  auto control = [&](auto set) {
    Expression e;
    set(e);
    const Positions p = face.evaluate(e);
    Eigen::VectorXd d(3 * p.rows());
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      d.segment<3>(3 * i) = (p.row(i) - rig.neutral.vertices.row(i)).transpose();
    return d;
  };
  std::vector<Eigen::VectorXd> columns;
  std::vector<int> column_group;
  auto& names = region_group_names();
  auto add = [&](const char* name, Eigen::VectorXd field) {
    columns.push_back(std::move(field));
    column_group.push_back(
        static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin()));
  };
  add("brow", control([](Expression& e) { e.brow_inner = 1; }));
  add("brow", control([](Expression& e) { e.brow_outer = 1; }));
  add("brow", control([](Expression& e) { e.brow_in = 1; }));
  add("eye", control([](Expression& e) { e.upper_lid = -1; }));
  add("eye", control([](Expression& e) { e.upper_lid = 1; }));
  add("eye", control([](Expression& e) { e.lower_lid = 1; }));
  add("cheek", control([](Expression& e) { e.cheek = 1; }));
  add("jaw", control([](Expression& e) { e.jaw = 0.17; }));
  add("mouth", control([](Expression& e) { e.corner_up = 1; }));
  add("mouth", control([](Expression& e) { e.corner_out = 1; }));
  add("mouth", control([](Expression& e) { e.corner_back = 1; }));
  add("mouth", control([](Expression& e) { e.lip_press = 1; }));
  add("mouth", control([](Expression& e) { e.lower_lip = 1; }));
  Eigen::MatrixXd fields(columns.front().size(), static_cast<Eigen::Index>(columns.size()));
  for (size_t c = 0; c < columns.size(); ++c) fields.col(static_cast<Eigen::Index>(c)) = columns[c];
  rig.regions =
      regions_from_motion(fields, column_group, feature_vertices(rig), rig.num_vertices());
  return rig;
}

}  // namespace blendmetric
