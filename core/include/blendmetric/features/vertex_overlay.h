// Per-vertex scalar fields of one expression for display (Studio overlays, rendered
// images): saliency, curvatures, displacement from the neutral, distance to a reference.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/features/surface_fields.h"
#include "blendmetric/geometry/mesh.h"

namespace blendmetric {

enum class OverlayField {
  kNone,
  kSaliency,        // mesh saliency (Eq. 3), units of mean curvature (1/length)
  kMeanCurvature,   // k_mean = (k_min + k_max)/2 (1/length), signed
  kGaussCurvature,  // k_gauss = k_min k_max (1/length^2), signed
  kMinCurvature,    // k_min (1/length), signed
  kMaxCurvature,    // k_max (1/length), signed
  kDisplacement,    // |f_i - b_0,i| (length)
  kDistance,        // |f_i - r_i| to a reference face of the same topology (length)
};

// "none", "saliency", "k_mean", "k_gauss", "k_min", "k_max", "displacement", "distance".
const std::vector<std::string>& overlay_names();
// Parses one of overlay_names(); throws InputError naming `field` otherwise.
OverlayField parse_overlay(const std::string& name, const std::string& field);
const char* to_string(OverlayField f);
// True for fields whose sign matters (curvatures): shown with a diverging colour map
// centred on zero.
bool overlay_is_signed(OverlayField f);

// The smallest difference of `field` that means anything on a face the size of `neutral`
// (N x 3): 1e-6 of the bounding box's largest side L for lengths, 1e-6 / L for the
// curvatures and saliency (1/length) and 1e-6 / L^2 for Gauss curvature. Single-precision
// positions (OBJ, glTF) carry about 1e-7 L of rounding, so a distance field after an exact
// fit is below it and shows as "no difference", not as a scale stretched over noise.
double overlay_resolution(OverlayField field, const Positions& neutral);

// Computes `field` for the face `positions` (N x 3, same connectivity as the analyzer).
//
// Inputs:
//   analyzer   built on the rig's neutral triangles; its buffers are reused
//   positions  N x 3 expression (length)
//   neutral    N x 3 neutral (used by kDisplacement)
//   reference  N x 3 reference face, or nullptr (kDistance then throws invalid_argument)
// Output: N values; empty for kNone. Curvature uses the default ball (2.3 mean edge
// lengths) at every vertex, saliency the paper's epsilon.
// `surface_vertex` (Rig::surface_vertex): seam duplicates get their surface vertex's value
// (the analyzer then being built on weld_triangles).
Eigen::VectorXd overlay_values(SurfaceAnalyzer& analyzer, OverlayField field,
                               const Positions& positions, const Positions& neutral,
                               const Positions* reference,
                               const std::vector<int>& surface_vertex = {});

}  // namespace blendmetric
