#include "blendmetric/assistant/fit_reference.h"

#include <sstream>

#include "blendmetric/io/input_error.h"

namespace blendmetric {

bool same_topology(const Mesh& a, const Mesh& b) {
  return a.num_vertices() == b.num_vertices() && a.triangles.rows() == b.triangles.rows() &&
         a.triangles == b.triangles;
}

FitReference reference_from_positions(const Rig& rig, const Positions& positions,
                                      const FeatureOptions& options,
                                      const std::string& description) {
  if (positions.rows() != rig.num_vertices()) {
    throw InputError(description + ": " + std::to_string(positions.rows()) +
                     " vertices, the rig has " + std::to_string(rig.num_vertices()));
  }
  FitReference r;
  r.description = description;
  r.positions = positions;
  FeatureExtractor fx(rig, options);
  r.features = fx.compute_positions(positions);
  return r;
}

FitReference reference_from_mesh(const Rig& rig, const Mesh& mesh, const Mesh* own_neutral,
                                 const FeatureOptions& options, const std::string& file) {
  // A neutral given with the reference must be the reference's own, whatever the rig's.
  if (own_neutral && !same_topology(mesh, *own_neutral)) {
    throw InputError(file, 0,
                     "its topology (" + std::to_string(mesh.num_vertices()) + " vertices, " +
                         std::to_string(mesh.num_triangles()) +
                         " triangles) differs from that of the neutral given with it (" +
                         std::to_string(own_neutral->num_vertices()) + " vertices, " +
                         std::to_string(own_neutral->num_triangles()) + " triangles)");
  }
  if (same_topology(mesh, rig.neutral))
    return reference_from_positions(rig, mesh.vertices, options, file);
  const std::string shape = std::to_string(mesh.num_vertices()) + " vertices, " +
                            std::to_string(mesh.num_triangles()) + " triangles";
  if (!own_neutral) {
    throw InputError(file, 0,
                     "its topology (" + shape + ") is not the rig's (" +
                         std::to_string(rig.num_vertices()) + " vertices, " +
                         std::to_string(rig.neutral.num_triangles()) +
                         " triangles) and no neutral of its own topology was given");
  }
  Rig own;
  own.name = file;
  own.neutral = *own_neutral;
  own.constraint = WeightConstraint::kBox;
  add_target(own, "reference", mesh.vertices);
  FitReference r;
  r.description = file + " (against its own neutral)";
  FeatureOptions o = options;
  FeatureExtractor fx(own, o);
  r.features = fx.compute(Eigen::VectorXd::Ones(1));
  return r;
}

FitReference reference_from_rig(const Rig& rig, const Rig& source, const Eigen::VectorXd& weights,
                                const FeatureOptions& options, const std::string& field) {
  check_weights(source, weights, field);
  FitReference r;
  std::ostringstream d;
  d << "rig '" << source.name << "' at";
  for (int k = 0; k < source.num_targets(); ++k) {
    if (weights[k] != 0) d << " " << source.target_names[k] << "=" << weights[k];
  }
  if (weights.isZero(0)) d << " its neutral";
  r.description = d.str();
  FeatureExtractor fx(source, options);
  r.features = fx.compute(weights);
  if (same_topology(source.neutral, rig.neutral)) r.positions = blend(source, weights);
  return r;
}

}  // namespace blendmetric
