#include "blendmetric/render/face_renderer.h"

#include "blendmetric/features/landmarks.h"
#include "blendmetric/geometry/vertex_welding.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/render/image_annotation.h"

namespace blendmetric::render {

std::array<float, 4> parse_background(const std::string& name, const std::string& field) {
  if (name == "white") return {1.0f, 1.0f, 1.0f, 1.0f};
  if (name == "grey" || name == "gray") return {0.86f, 0.86f, 0.87f, 1.0f};
  if (name == "dark") return {0.13f, 0.13f, 0.15f, 1.0f};
  if (name == "transparent") return {0.0f, 0.0f, 0.0f, 0.0f};
  throw InputError(field + ": unknown background '" + name +
                   "' (white, grey, dark or transparent)");
}

std::vector<int> default_landmarks(const Rig& rig) {
  const UnitBoxTransform transform = unit_box_transform(rig.neutral.vertices, rig.feature_region);
  return select_landmarks(rig, transform, rig.feature_region, LandmarkOptions{});
}

FaceRenderer::FaceRenderer(const Rig& rig, const FaceRenderOptions& options, GlContext* context)
    : rig_(rig), options_(options) {
  if (options.width < 1 || options.height < 1 || options.width > 8192 || options.height > 8192) {
    throw InputError("--size: width and height must be 1 to 8192 pixels");
  }
  if (context == nullptr) {
    own_context_ = create_offscreen_context();
  } else {
    context->make_current();
  }
  target_ = std::make_unique<RenderTarget>(options.samples);
  mesh_ = std::make_unique<MeshRenderer>();
  mesh_->set_mesh(rig.neutral);
  if (options.landmarks) mesh_->set_landmarks(default_landmarks(rig));
  if (options.overlay != OverlayField::kNone) {
    analyzer_ = std::make_unique<SurfaceAnalyzer>(
        weld_triangles(rig.neutral.triangles, rig.surface_vertex), rig.num_vertices());
  }
  camera_ = front_view(rig, static_cast<float>(options.width) / static_cast<float>(options.height));
}

FaceRenderer::~FaceRenderer() = default;

Image FaceRenderer::render(const Eigen::VectorXd& weights, const Positions* reference) {
  if (own_context_) own_context_->make_current();
  blend(rig_, weights, positions_);
  mesh_->set_positions(positions_);
  DrawStyle style;
  style.wireframe = options_.wireframe;
  style.landmarks = options_.landmarks;
  style.isolines = options_.isolines;
  const bool overlay = options_.overlay != OverlayField::kNone;
  if (overlay) {
    const Eigen::VectorXd values =
        overlay_values(*analyzer_, options_.overlay, positions_, rig_.neutral.vertices, reference,
                       rig_.surface_vertex);
    mesh_->set_scalars(values);
    const bool symmetric = overlay_is_signed(options_.overlay);
    last_range_ = options_.range
                      ? *options_.range
                      : robust_range(values, symmetric, 0.02,
                                     overlay_resolution(options_.overlay, rig_.neutral.vertices));
    style.overlay = true;
    style.range = last_range_;
    style.colormap = symmetric ? ColorMapKind::kDiverging : ColorMapKind::kViridis;
  }
  const float aspect = static_cast<float>(options_.width) / static_cast<float>(options_.height);
  target_->begin(options_.width, options_.height, options_.background);
  mesh_->draw(camera_, aspect, style);
  target_->resolve();
  Image image = target_->read_pixels();
  if (overlay && options_.color_bar) {
    draw_color_bar(image, last_range_, style.colormap, to_string(options_.overlay));
  }
  return image;
}

}  // namespace blendmetric::render
