#include "blendmetric/features/vertex_overlay.h"

#include <stdexcept>

#include "blendmetric/io/input_error.h"

namespace blendmetric {

const std::vector<std::string>& overlay_names() {
  static const std::vector<std::string> names = {"none",  "saliency", "k_mean",       "k_gauss",
                                                 "k_min", "k_max",    "displacement", "distance"};
  return names;
}

OverlayField parse_overlay(const std::string& name, const std::string& field) {
  const auto& names = overlay_names();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<OverlayField>(i);
  }
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  throw InputError(field + ": unknown overlay '" + name + "' (one of " + all + ")");
}

const char* to_string(OverlayField f) { return overlay_names()[static_cast<size_t>(f)].c_str(); }

bool overlay_is_signed(OverlayField f) {
  return f == OverlayField::kMeanCurvature || f == OverlayField::kGaussCurvature ||
         f == OverlayField::kMinCurvature || f == OverlayField::kMaxCurvature;
}

Eigen::VectorXd overlay_values(SurfaceAnalyzer& analyzer, OverlayField field,
                               const Positions& positions, const Positions& neutral,
                               const Positions* reference, const std::vector<int>& surface_vertex) {
  switch (field) {
    case OverlayField::kNone:
      return {};
    case OverlayField::kDisplacement:
      return (positions - neutral).rowwise().norm();
    case OverlayField::kDistance:
      if (reference == nullptr || reference->rows() != positions.rows()) {
        throw std::invalid_argument(
            "overlay 'distance' needs a reference face of the same vertex count");
      }
      return (positions - *reference).rowwise().norm();
    default:
      break;
  }
  SurfaceFieldOptions opt;
  opt.curvature.radius = 0;  // radius_factor x mean edge length, at every vertex
  opt.compute_saliency = field == OverlayField::kSaliency;
  const SurfaceFields& f = analyzer.compute(positions, opt);
  Eigen::VectorXd v;
  switch (field) {
    case OverlayField::kSaliency:
      v = f.saliency;
      break;
    case OverlayField::kMeanCurvature:
      v = f.k_mean;
      break;
    case OverlayField::kGaussCurvature:
      v = f.k_gauss;
      break;
    case OverlayField::kMinCurvature:
      v = f.curvature.k_min;
      break;
    default:
      v = f.curvature.k_max;
  }
  for (size_t i = 0; i < surface_vertex.size() && i < static_cast<size_t>(v.size()); ++i)
    v[static_cast<Eigen::Index>(i)] = v[surface_vertex[i]];
  return v;
}

double overlay_resolution(OverlayField field, const Positions& neutral) {
  double side = 0;
  if (neutral.rows() > 0)
    side = (neutral.colwise().maxCoeff() - neutral.colwise().minCoeff()).maxCoeff();
  if (!(side > 0)) side = 1;
  constexpr double kRelative = 1e-6;
  switch (field) {
    case OverlayField::kDisplacement:
    case OverlayField::kDistance:
      return kRelative * side;
    case OverlayField::kGaussCurvature:
      return kRelative / (side * side);
    case OverlayField::kNone:
      return 0;
    default:
      return kRelative / side;  // saliency and the curvatures, 1/length
  }
}

}  // namespace blendmetric
