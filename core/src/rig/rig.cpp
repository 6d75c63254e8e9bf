#include "blendmetric/rig/rig.h"

#include <algorithm>
#include <cmath>

#include "blendmetric/geometry/vertex_welding.h"
#include "blendmetric/io/input_error.h"

namespace blendmetric {

const char* to_string(WeightConstraint c) {
  return c == WeightConstraint::kSimplex ? "simplex" : "box";
}

WeightConstraint parse_constraint(const std::string& text, const std::string& field) {
  if (text == "simplex") return WeightConstraint::kSimplex;
  if (text == "box") return WeightConstraint::kBox;
  throw InputError(field + ": constraint must be 'simplex' or 'box', got '" + text + "'");
}

int Rig::target_index(const std::string& name) const {
  for (int k = 0; k < num_targets(); ++k) {
    if (target_names[k] == name) return k;
  }
  return -1;
}

int weld_seams(Rig& rig) {
  rig.surface_vertex.clear();
  if (rig.num_vertices() == 0) return 0;
  const Positions& v = rig.neutral.vertices;
  const double diagonal = (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
  std::vector<int> rep = coincident_vertices(v, rig.deltas, 1e-6 * diagonal);
  const int welded = welded_count(rep);
  if (welded == 0) return 0;
  rig.surface_vertex = std::move(rep);
  rig.notes.push_back("welded " + std::to_string(welded) +
                      " seam vertices (same place in the neutral and every target) for geometry");
  return welded;
}

Triangles surface_triangles(const Rig& rig) {
  if (rig.surface_vertex.empty()) return rig.neutral.triangles;
  const std::vector<int> all = feature_vertices(rig);
  std::vector<char> in(static_cast<size_t>(rig.num_vertices()), 0);
  for (int v : all) in[static_cast<size_t>(v)] = 1;
  const Triangles& t = rig.neutral.triangles;
  Triangles kept(t.rows(), 3);
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    if (in[static_cast<size_t>(t(i, 0))] && in[static_cast<size_t>(t(i, 1))] &&
        in[static_cast<size_t>(t(i, 2))])
      kept.row(m++) = t.row(i);
  }
  kept.conservativeResize(m, 3);
  return weld_triangles(kept, rig.surface_vertex);
}

std::vector<int> feature_vertices(const Rig& rig) {
  if (!rig.feature_region.empty()) return rig.feature_region;
  std::vector<int> all(static_cast<size_t>(rig.num_vertices()));
  for (int i = 0; i < rig.num_vertices(); ++i) all[static_cast<size_t>(i)] = i;
  return all;
}

Eigen::MatrixXd deltas_of(const Rig& rig, const std::vector<int>& vertices) {
  Eigen::MatrixXd d(3 * static_cast<Eigen::Index>(vertices.size()), rig.num_targets());
  for (size_t i = 0; i < vertices.size(); ++i) {
    d.middleRows(3 * static_cast<Eigen::Index>(i), 3) =
        rig.deltas.middleRows(3 * static_cast<Eigen::Index>(vertices[i]), 3);
  }
  return d;
}

void add_target(Rig& rig, const std::string& name, const Positions& target_positions) {
  const Eigen::Index n3 = 3 * static_cast<Eigen::Index>(rig.num_vertices());
  const Eigen::Index k = rig.deltas.cols();
  if (rig.deltas.rows() != n3) rig.deltas.resize(n3, 0);
  rig.deltas.conservativeResize(n3, k + 1);
  const Positions d = target_positions - rig.neutral.vertices;
  rig.deltas.col(k) = Eigen::Map<const Eigen::VectorXd>(d.data(), n3);
  rig.target_names.push_back(name);
}

void blend(const Rig& rig, const Eigen::VectorXd& weights, Positions& out) {
  out.resize(rig.num_vertices(), 3);
  Eigen::Map<Eigen::VectorXd> flat(out.data(), out.size());
  flat =
      Eigen::Map<const Eigen::VectorXd>(rig.neutral.vertices.data(), rig.neutral.vertices.size());
  if (rig.num_targets() > 0) flat.noalias() += rig.deltas * weights;
}

Positions blend(const Rig& rig, const Eigen::VectorXd& weights) {
  Positions out;
  blend(rig, weights, out);
  return out;
}

void check_weights(const Rig& rig, const Eigen::VectorXd& w, const std::string& field) {
  if (w.size() != rig.num_targets()) {
    throw InputError(field + ": expected " + std::to_string(rig.num_targets()) + " weights, got " +
                     std::to_string(w.size()));
  }
  constexpr double tol = 1e-9;
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    if (!std::isfinite(w[k]))
      throw InputError(field + ": weight " + std::to_string(k + 1) + " is not finite");
    if (w[k] < -tol || w[k] > 1 + tol) {
      throw InputError(field + ": weight '" + rig.target_names[k] + "' = " + std::to_string(w[k]) +
                       " outside [0,1]");
    }
  }
  if (rig.constraint == WeightConstraint::kSimplex && w.sum() > 1 + 1e-6) {
    throw InputError(field + ": weights sum to " + std::to_string(w.sum()) +
                     ", above 1 (the rig's constraint is simplex)");
  }
}

Eigen::VectorXd project_bounded_simplex(const Eigen::VectorXd& w, const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper, double budget) {
  auto clamp = [&](double tau) {
    return (w.array() - tau).cwiseMax(lower.array()).cwiseMin(upper.array()).matrix().eval();
  };
  const Eigen::VectorXd x = clamp(0.0);
  if (x.sum() <= budget) return x;
  if (lower.sum() >= budget) return lower;
  // The clamped sum falls monotonically in tau, from above the budget at 0 to sum lower at
  // the largest w - lower: bisection, exact to machine precision after 100 halvings.
  double lo = 0.0, hi = (w - lower).maxCoeff();
  for (int it = 0; it < 100; ++it) {
    const double tau = 0.5 * (lo + hi);
    (clamp(tau).sum() > budget ? lo : hi) = tau;
  }
  return clamp(hi);
}

Eigen::VectorXd project_capped_simplex(const Eigen::VectorXd& w, double budget) {
  if (budget <= 0.0) return Eigen::VectorXd::Zero(w.size());
  return project_bounded_simplex(w, Eigen::VectorXd::Zero(w.size()),
                                 Eigen::VectorXd::Ones(w.size()), budget);
}

Eigen::VectorXd project_weights(const Rig& rig, const Eigen::VectorXd& w) {
  if (rig.constraint == WeightConstraint::kBox) return w.cwiseMax(0.0).cwiseMin(1.0);
  return project_capped_simplex(w, 1.0);
}

}  // namespace blendmetric
