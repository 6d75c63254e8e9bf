// Runs Blendmetric Studio without a display: Dear ImGui over an OSMesa context, frames
// drawn into an offscreen target, input synthesised by the caller. Used by
// `blendmetric-studio --screenshot`, the UI tests and the frame benchmark.
#pragma once

#include <memory>
#include <string>

#include "blendmetric/render/gl_context.h"
#include "blendmetric/render/image.h"
#include "blendmetric/render/render_target.h"
#include "blendmetric/studio/studio_app.h"

struct ImGuiContext;

namespace blendmetric::studio {

class HeadlessHost {
 public:
  HeadlessHost(int width, int height, const StudioOptions& options);
  ~HeadlessHost();
  HeadlessHost(const HeadlessHost&) = delete;
  HeadlessHost& operator=(const HeadlessHost&) = delete;

  // One frame of the whole UI with the given input state.
  void frame();
  // Synthetic input for the next frames (screen pixels, left button).
  void mouse_move(float x, float y);
  void mouse_button(bool down, int button = 0);
  // A key press (one frame down, then up on the next), as a GLFW key code.
  void key_press(int glfw_key);
  // Shift held (true) or released for the next frames.
  void hold_shift(bool down);
  // Text typed into the focused field in the next frame (UTF-8).
  void type_text(const std::string& text);
  // Runs frames while moving the mouse from (x0, y0) to (x1, y1) with the button held.
  void drag(float x0, float y0, float x1, float y1, int steps = 8);
  void click(float x, float y);

  // The pixels of the last frame, top row first.
  render::Image screenshot() const;
  StudioApp& app() { return *app_; }

 private:
  std::unique_ptr<render::GlContext> context_;
  ImGuiContext* imgui_ = nullptr;
  std::unique_ptr<render::RenderTarget> target_;
  std::unique_ptr<StudioApp> app_;
  int width_, height_;
  int pending_key_ = -1, release_key_ = -1;
};

}  // namespace blendmetric::studio
