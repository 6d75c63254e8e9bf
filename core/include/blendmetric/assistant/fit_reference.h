// The face a fit aims at (paper 5.2, F_ref of Eq. 8), from any of the sources the
// assistant accepts:
//   - a mesh with the fitted rig's topology (same vertex count, order and triangles);
//   - a mesh of another topology together with its own neutral: the features are
//     statistics over landmarks, so they are computed against that neutral (a one-target
//     rig: neutral -> mesh, landmarks chosen by its own displacement variance);
//   - an expression (weights) of another rig of any topology, against that rig's own
//     neutral, landmarks and feature region;
//   - an expression of the fitted rig itself (an expressions-file row).
// Positions in the fitted rig's vertex order are kept when the topology allows, so the
// geometric solver and the vertex RMS error can be used too.
#pragma once

#include <string>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct FitReference {
  std::string description;   // for reports ("face.obj", "rig 'x' at weights ...")
  Eigen::VectorXd features;  // the 55 raw features, against the reference's own neutral
  Positions positions;       // full-mesh positions in the fitted rig's vertex order, or empty
  bool has_positions() const { return positions.rows() > 0; }
};

// True when `mesh` has `rig`'s vertex count and the same triangles.
bool same_topology(const Mesh& a, const Mesh& b);

// A face given by positions in the fitted rig's vertex order.
FitReference reference_from_positions(const Rig& rig, const Positions& positions,
                                      const FeatureOptions& options,
                                      const std::string& description);
// A mesh read from `file` (named in errors). With the rig's topology its own vertices
// are used; otherwise `own_neutral` (the neutral of the mesh's topology) is required:
// InputError naming `file` when it is missing or has another topology than the mesh.
FitReference reference_from_mesh(const Rig& rig, const Mesh& mesh, const Mesh* own_neutral,
                                 const FeatureOptions& options, const std::string& file);
// An expression of `source` (any topology) at `weights` (checked against source's
// constraint; InputError naming `field`). Positions are kept when `source` has the
// fitted rig's topology.
FitReference reference_from_rig(const Rig& rig, const Rig& source, const Eigen::VectorXd& weights,
                                const FeatureOptions& options, const std::string& field);

}  // namespace blendmetric
