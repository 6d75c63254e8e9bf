// The one interface the renderer needs from a context backend: make an OpenGL 3.3 core
// context current. Two backends implement it: an OSMesa offscreen context (no display)
// and a GLFW window (window_context.h). Drawing code is the same for both; it always
// draws into a RenderTarget (render_target.h).
#pragma once

#include <memory>
#include <string>

namespace blendmetric::render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void make_current() = 0;
  // "OSMesa: llvmpipe ..." or "GLFW: <GL_RENDERER>", for logs and --version.
  virtual std::string description() const = 0;
};

// An offscreen OpenGL 3.3 core context (OSMesa), current on return, GL functions loaded.
// Throws std::runtime_error when OSMesa cannot create one.
std::unique_ptr<GlContext> create_offscreen_context();

}  // namespace blendmetric::render
