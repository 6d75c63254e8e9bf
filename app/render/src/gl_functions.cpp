#include "blendmetric/render/gl_functions.h"

#include <cstring>
#include <stdexcept>
#include <string>

#define BLENDMETRIC_GL_DEFINE(type, name) type blendmetric_##name = nullptr;
extern "C" {
BLENDMETRIC_GL_FUNCTIONS(BLENDMETRIC_GL_DEFINE)
}
#undef BLENDMETRIC_GL_DEFINE

namespace blendmetric::render {

void load_gl_functions(GlProcLoader loader) {
#define BLENDMETRIC_GL_LOAD(type, name)                                          \
  blendmetric_##name = reinterpret_cast<type>(loader(#name));                    \
  if (blendmetric_##name == nullptr && std::strcmp(#name, "glClipControl") != 0) \
    throw std::runtime_error(std::string("OpenGL context lacks ") + #name);
  BLENDMETRIC_GL_FUNCTIONS(BLENDMETRIC_GL_LOAD)
#undef BLENDMETRIC_GL_LOAD
}

std::string gl_renderer() { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }

}  // namespace blendmetric::render
