// OSMesa backend: a core-profile context over a 1x1 client buffer (all drawing goes to
// framebuffer objects, so the default framebuffer only has to exist).
#include <GL/osmesa.h>

#include <array>
#include <stdexcept>

#include "blendmetric/render/gl_context.h"
#include "blendmetric/render/gl_loader.h"

namespace blendmetric::render {
namespace {

class OffscreenContext final : public GlContext {
 public:
  OffscreenContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr)
      throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core context");
    make_current();
    load_gl_functions(
        [](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); });
  }
  ~OffscreenContext() override { OSMesaDestroyContext(context_); }
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void make_current() override {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw std::runtime_error("OSMesa could not make its context current");
    }
  }
  std::string description() const override { return std::string("OSMesa: ") + gl_renderer(); }

 private:
  OSMesaContext context_ = nullptr;
  std::array<unsigned char, 4> buffer_{};
};

}  // namespace

std::unique_ptr<GlContext> create_offscreen_context() {
  return std::make_unique<OffscreenContext>();
}

}  // namespace blendmetric::render
