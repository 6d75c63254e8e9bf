// Loading the GL functions of gl_functions.h, without pulling in any GL header (so a
// backend can include its own, e.g. GL/osmesa.h, which drags in the legacy GL/gl.h).
#pragma once

#include <string>

namespace blendmetric::render {

using GlProcLoader = void* (*)(const char* name);

// Loads every function of gl_functions.h through `loader` (e.g. OSMesaGetProcAddress).
// Throws std::runtime_error naming the first function the context lacks (glClipControl, a
// 4.5 function the ImGui backend only calls on 4.5 contexts, may be missing).
void load_gl_functions(GlProcLoader loader);

// GL_RENDERER of the current context.
std::string gl_renderer();

}  // namespace blendmetric::render
