// GLFW backend: a resizable window with an OpenGL 3.3 core context, for the Studio.
#pragma once

#include <string>

#include "blendmetric/render/gl_context.h"

struct GLFWwindow;

namespace blendmetric::render {

class WindowContext final : public GlContext {
 public:
  // Opens a window (GL functions loaded). Throws std::runtime_error when GLFW cannot
  // initialise (no display) or the driver offers no 3.3 core context.
  // A width x height window (screen coordinates); with `fit_to_screen` no larger than the
  // primary monitor's work area.
  WindowContext(int width, int height, const std::string& title, bool fit_to_screen = false);
  ~WindowContext() override;
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;

  void make_current() override;
  std::string description() const override;
  GLFWwindow* window() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

// True when GLFW can open a window here (a display is reachable).
bool display_available();

}  // namespace blendmetric::render
