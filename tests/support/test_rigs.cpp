#include "support/test_rigs.h"

#include <cmath>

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
