#include "support/test_rigs.h"

#include <cmath>
#include <cstdlib>
#include <map>

#include "support/analytic_meshes.h"

namespace blendmetric::testing {

Rig sphere_rig(int levels) {
  Rig rig;
  rig.name = "sphere-rig";
  rig.neutral = icosphere(1.0, levels);
  rig.constraint = WeightConstraint::kSimplex;
  const Positions& v = rig.neutral.vertices;
  Positions a = v, b = v, c = v;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const double x = v(i, 0), y = v(i, 1), z = v(i, 2);
    if (x > 0.5) a(i, 0) += 0.2 * std::pow(std::sin(M_PI * (x - 0.5)), 2);
    if (y > 0.5) b(i, 1) -= 0.1 * std::pow(std::sin(M_PI * (y - 0.5)), 2);
    if (z > 0.8) c(i, 2) += 0.05;
  }
  add_target(rig, "push_x", a);
  add_target(rig, "pull_y", b);
  add_target(rig, "lift_z", c);
  return rig;
}

}  // namespace blendmetric::testing

namespace blendmetric::testing {

Rig grid_rig(int n) {
  Rig rig;
  rig.name = "grid-rig";
  rig.neutral = bump_plane(1.0, n, 0.3, 0.6);
  const Positions& v = rig.neutral.vertices;
  const double centers[5][2] = {{-0.5, 0.5}, {0.5, 0.5}, {0, 0}, {-0.5, -0.5}, {0.5, -0.5}};
  for (int k = 0; k < 5; ++k) {
    Positions t = v;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const double dx = v(i, 0) - centers[k][0], dy = v(i, 1) - centers[k][1];
      const double g = std::exp(-(dx * dx + dy * dy) / (2 * 0.2 * 0.2));
      t(i, 2) += 0.1 * g;
      t(i, k % 2) += 0.03 * g * (k % 3 - 1);
    }
    add_target(rig, "t" + std::to_string(k), t);
  }
  return rig;
}

}  // namespace blendmetric::testing

namespace blendmetric::testing {

Rig many_target_grid_rig(int n, int targets) {
  Rig rig;
  rig.name = "many-target-grid-rig";
  rig.neutral = bump_plane(1.0, n, 0.3, 0.6);
  const Positions& v = rig.neutral.vertices;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(targets))));
  for (int k = 0; k < targets; ++k) {
    const double cx = -0.8 + 1.6 * (k % side + 0.5) / side + 0.05 * std::sin(3.0 * k);
    const double cy = -0.8 + 1.6 * (k / side + 0.5) / side + 0.05 * std::cos(5.0 * k);
    Positions t = v;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const double dx = v(i, 0) - cx, dy = v(i, 1) - cy;
      const double g = std::exp(-(dx * dx + dy * dy) / (2 * 0.15 * 0.15));
      t(i, 2) += (0.05 + 0.002 * k) * g;
      t(i, k % 2) += 0.02 * g;
    }
    add_target(rig, "t" + std::to_string(k), t);
  }
  return rig;
}

Rig subdivided_rig(const Rig& rig) {
  const Mesh& m = rig.neutral;
  const int nv = m.num_vertices();
  std::map<std::pair<int, int>, int> midpoint;
  std::vector<std::pair<int, int>> ends;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    const int id = nv + static_cast<int>(ends.size());
    midpoint.emplace(key, id);
    ends.push_back(key);
    return id;
  };
  std::vector<int> polys;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const int a = m.triangles(t, 0), b = m.triangles(t, 1), c = m.triangles(t, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    for (int x : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) polys.push_back(x);
  }
  auto subdivide = [&](const Positions& p) {
    Positions out(nv + static_cast<Eigen::Index>(ends.size()), 3);
    out.topRows(nv) = p;
    for (size_t i = 0; i < ends.size(); ++i) {
      out.row(nv + static_cast<Eigen::Index>(i)) =
          0.5 * (p.row(ends[i].first) + p.row(ends[i].second));
    }
    return out;
  };
  Rig r;
  r.name = rig.name + "-subdivided";
  r.constraint = rig.constraint;
  r.neutral.vertices = subdivide(m.vertices);
  r.neutral.polygon_indices = polys;
  r.neutral.polygon_offsets.clear();
  for (size_t i = 0; i <= polys.size(); i += 3)
    r.neutral.polygon_offsets.push_back(static_cast<int>(i));
  triangulate_polygons(r.neutral);
  for (int k = 0; k < rig.num_targets(); ++k) {
    Positions target = m.vertices;
    Eigen::Map<Eigen::VectorXd>(target.data(), target.size()) += rig.deltas.col(k);
    add_target(r, rig.target_names[k], subdivide(target));
  }
  if (!rig.feature_region.empty()) {
    std::vector<char> in(static_cast<size_t>(nv), 0);
    for (int v : rig.feature_region) in[static_cast<size_t>(v)] = 1;
    r.feature_region = rig.feature_region;
    for (size_t i = 0; i < ends.size(); ++i) {
      if (in[static_cast<size_t>(ends[i].first)] && in[static_cast<size_t>(ends[i].second)]) {
        r.feature_region.push_back(nv + static_cast<int>(i));
      }
    }
  }
  r.landmarks = rig.landmarks;
  return r;
}

}  // namespace blendmetric::testing

namespace blendmetric::testing {

std::filesystem::path ict_facekit_path() {
  if (const char* env = std::getenv("BLENDMETRIC_ICT_FACEKIT")) {
    if (std::filesystem::exists(std::filesystem::path(env) / "FaceXModel")) return env;
  }
  const auto p = std::filesystem::path(BLENDMETRIC_SOURCE_DIR) / ".." / "shared" / "ict-facekit";
  if (std::filesystem::exists(p / "FaceXModel" / "generic_neutral_mesh.obj")) return p;
  return {};
}

}  // namespace blendmetric::testing

namespace blendmetric::testing {

Positions off_span_blend(const Rig& rig, const Eigen::VectorXd& weights, double grow) {
  const Positions& neutral = rig.neutral.vertices;
  Positions p = blend(rig, weights);
  const double lo = neutral.col(0).minCoeff(), hi = neutral.col(0).maxCoeff();
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    const double factor = 1 + grow * (neutral(v, 0) - lo) / std::max(hi - lo, 1e-300);
    p.row(v) = neutral.row(v) + factor * (p.row(v) - neutral.row(v));
  }
  return p;
}

}  // namespace blendmetric::testing
