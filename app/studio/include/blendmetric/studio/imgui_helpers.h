// Small conversions the Studio's panels share between Blendmetric's types and Dear ImGui's:
// a GL texture as an ImGui image, a colour-map colour as an ImGui colour, a number as text.
#pragma once

#include <imgui.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "blendmetric/report/colormap.h"

namespace blendmetric::studio {

// A GL texture name as ImGui::Image takes it.
inline ImTextureID as_texture(unsigned id) {
  return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id));
}

// A colour-map colour (0..255 channels) as an ImGui colour.
inline ImU32 rgb(const Rgb& c, int alpha = 255) { return IM_COL32(c[0], c[1], c[2], alpha); }

// `v` printed with a printf format of one double ("%.4f").
inline std::string format_number(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace blendmetric::studio
