#include "blendmetric/assistant/geometric_fit.h"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <numeric>

#include "blendmetric/io/input_error.h"

namespace blendmetric {

Eigen::VectorXd constrained_least_squares(const Eigen::MatrixXd& G, const Eigen::VectorXd& c,
                                          WeightConstraint constraint,
                                          const GeometricFitOptions& options, int* iterations,
                                          bool* converged) {
  const Eigen::Index n = c.size();
  Rig shape;  // project_weights needs only the constraint and the target count
  shape.constraint = constraint;
  shape.target_names.resize(static_cast<size_t>(n));
  auto project = [&](const Eigen::VectorXd& w) {
    return options.limits ? project_weights(shape, *options.limits, w) : project_weights(shape, w);
  };
  if (iterations) *iterations = 0;
  if (converged) *converged = true;
  if (n == 0) return Eigen::VectorXd();
  const double L = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G, Eigen::EigenvaluesOnly)
                       .eigenvalues()
                       .maxCoeff();
  Eigen::VectorXd x = project(Eigen::VectorXd::Zero(n));
  if (!(L > 0)) return x;  // G = 0: every feasible w is optimal
  Eigen::VectorXd y = x, x_prev = x;
  double t = 1;
  bool done = false;
  int it = 0;
  for (; it < options.max_iterations && !done; ++it) {
    const Eigen::VectorXd grad = G * y - c;
    x_prev = x;
    x = project(y - grad / L);
    // Fixed-point residual of the projected gradient map at the new point.
    const Eigen::VectorXd gx = G * x - c;
    const double residual = (x - project(x - gx / L)).norm();
    done = residual <= options.tolerance * std::max(1.0, x.norm());
    // Adaptive restart (O'Donoghue and Candes): drop the momentum when it points uphill.
    if (grad.dot(x - x_prev) > 0) {
      t = 1;
      y = x;
      continue;
    }
    const double t_next = 0.5 * (1 + std::sqrt(1 + 4 * t * t));
    y = x + ((t - 1) / t_next) * (x - x_prev);
    t = t_next;
  }
  if (iterations) *iterations = it;
  if (converged) *converged = done;
  return x;
}

double vertex_rms_error(const Rig& rig, const Eigen::VectorXd& weights, const Positions& reference,
                        const std::vector<int>& vertices) {
  const Positions f = blend(rig, weights);
  double sum = 0;
  const size_t count = vertices.empty() ? static_cast<size_t>(f.rows()) : vertices.size();
  for (size_t i = 0; i < count; ++i) {
    const int v = vertices.empty() ? static_cast<int>(i) : vertices[i];
    sum += (f.row(v) - reference.row(v)).squaredNorm();
  }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

GeometricFitSummary fit_geometric(const Rig& rig, const Positions& reference,
                                  const GeometricFitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (reference.rows() != rig.num_vertices()) {
    throw InputError("reference: " + std::to_string(reference.rows()) + " vertices, the rig has " +
                     std::to_string(rig.num_vertices()) +
                     " (the geometric fit needs the rig's topology)");
  }
  if (options.limits) {
    const std::string bad = options.limits->invalid(rig);
    if (!bad.empty()) throw InputError(bad);
  }
  std::vector<int> vertices = feature_vertices(rig);
  if (!options.feature_region_only) {
    vertices.resize(static_cast<size_t>(rig.num_vertices()));
    std::iota(vertices.begin(), vertices.end(), 0);
  }
  const Eigen::MatrixXd B = deltas_of(rig, vertices);
  Eigen::VectorXd d(3 * static_cast<Eigen::Index>(vertices.size()));
  for (size_t i = 0; i < vertices.size(); ++i) {
    d.segment<3>(3 * static_cast<Eigen::Index>(i)) =
        (reference.row(vertices[i]) - rig.neutral.vertices.row(vertices[i])).transpose();
  }
  const Eigen::MatrixXd G = B.transpose() * B;
  const Eigen::VectorXd c = B.transpose() * d;
  GeometricFitSummary s;
  s.weights = constrained_least_squares(G, c, rig.constraint, options, &s.iterations, &s.converged);
  s.vertex_rms = vertex_rms_error(rig, s.weights, reference, vertices);
  s.nonzero = static_cast<int>((s.weights.array() > 0).count());
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace blendmetric
