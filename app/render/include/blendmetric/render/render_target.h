// An offscreen framebuffer to draw a view into: multisampled colour and depth where the
// context offers it, resolved into a texture (shown by the Studio with ImGui::Image) that
// can be read back as an Image (headless rendering, screenshots, tests).
#pragma once

#include <array>

#include "blendmetric/render/image.h"

namespace blendmetric::render {

class RenderTarget {
 public:
  // `samples` is a request, capped to the context's GL_MAX_SAMPLES; 1 disables MSAA.
  explicit RenderTarget(int samples = 4);
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  // Binds the drawing framebuffer at width x height pixels (reallocating on a size
  // change), sets the viewport and clears to `background` (RGBA in [0, 1]).
  void begin(int width, int height, const std::array<float, 4>& background);
  // Resolves the multisampled drawing into the texture; call after drawing.
  void resolve();
  // The resolved pixels, top row first (after resolve()).
  Image read_pixels() const;

  unsigned texture() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }

 private:
  void allocate(int width, int height);
  void release();

  int requested_samples_ = 4, samples_ = 1;
  int width_ = 0, height_ = 0;
  unsigned draw_fbo_ = 0, color_rb_ = 0, depth_rb_ = 0;
  unsigned resolve_fbo_ = 0, texture_ = 0, resolve_depth_rb_ = 0;
};

}  // namespace blendmetric::render
