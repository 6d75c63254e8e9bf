// Renders expressions of one rig to images, headless or in whatever context is current:
// the same camera for every expression (front_view), clay or a scalar overlay with its
// colour bar. Used by `blendmetric render`, `blendmetric stimuli`, the experiment
// report's thumbnails and the Studio's screenshots.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/features/vertex_overlay.h"
#include "blendmetric/render/camera.h"
#include "blendmetric/render/gl_context.h"
#include "blendmetric/render/image.h"
#include "blendmetric/render/mesh_renderer.h"
#include "blendmetric/render/render_target.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric::render {

// "white", "grey", "dark", "transparent" (RGBA in [0, 1]).
std::array<float, 4> parse_background(const std::string& name, const std::string& field);

struct FaceRenderOptions {
  int width = 512, height = 512;
  OverlayField overlay = OverlayField::kNone;
  std::optional<ScalarRange> range;  // default: robust_range() of each image's values
  int isolines = 0;
  bool wireframe = false;
  bool landmarks = false;
  bool color_bar = true;  // drawn when an overlay is shown
  std::array<float, 4> background{1.0f, 1.0f, 1.0f, 1.0f};
  int samples = 4;
};

class FaceRenderer {
 public:
  // Creates an OSMesa context when `context` is null (headless); otherwise draws in the
  // caller's current context. The camera is front_view(rig, width/height).
  FaceRenderer(const Rig& rig, const FaceRenderOptions& options, GlContext* context = nullptr);
  ~FaceRenderer();

  // The face for `weights` (checked against the rig's constraint by the caller).
  // `reference` is needed by the "distance" overlay only.
  Image render(const Eigen::VectorXd& weights, const Positions* reference = nullptr);
  // The range the last render() mapped its overlay onto.
  const ScalarRange& last_range() const { return last_range_; }
  const Camera& camera() const { return camera_; }

 private:
  const Rig& rig_;
  FaceRenderOptions options_;
  std::unique_ptr<GlContext> own_context_;
  std::unique_ptr<RenderTarget> target_;
  std::unique_ptr<MeshRenderer> mesh_;
  std::unique_ptr<SurfaceAnalyzer> analyzer_;
  Camera camera_;
  Positions positions_;
  ScalarRange last_range_;
};

// Landmark vertices as the features choose them (default landmark options).
std::vector<int> default_landmarks(const Rig& rig);

}  // namespace blendmetric::render
