#include "blendmetric/render/window_context.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <stdexcept>

#include "blendmetric/render/gl_loader.h"

namespace blendmetric::render {

WindowContext::WindowContext(int width, int height, const std::string& title, bool fit_to_screen) {
  if (!glfwInit()) throw std::runtime_error("GLFW could not initialise (is a display available?)");
  if (fit_to_screen) {
    int x = 0, y = 0, w = 0, h = 0;
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor())
      glfwGetMonitorWorkarea(monitor, &x, &y, &w, &h);
    // Leave room for the window's decorations.
    if (w > 0 && h > 0) {
      width = std::min(width, w - 16);
      height = std::min(height, h - 48);
    }
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    glfwTerminate();
    throw std::runtime_error("GLFW could not open a window with an OpenGL 3.3 core context");
  }
  make_current();
  glfwSwapInterval(1);
  load_gl_functions(
      [](const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); });
}

WindowContext::~WindowContext() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void WindowContext::make_current() { glfwMakeContextCurrent(window_); }

std::string WindowContext::description() const { return std::string("GLFW: ") + gl_renderer(); }

bool display_available() {
  if (!glfwInit()) return false;
  glfwTerminate();
  return true;
}

}  // namespace blendmetric::render
