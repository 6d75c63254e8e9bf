// Drawing on a rendered Image on the CPU: text labels and the colour bar of a scalar
// overlay, so headless images (render, stimuli, report thumbnails) carry the same legend
// the Studio shows.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "blendmetric/render/image.h"
#include "blendmetric/render/scalar_range.h"

namespace blendmetric::render {

using Rgba8 = std::array<std::uint8_t, 4>;

// Draws `text` with its top-left corner at (x, y) pixels, each font pixel `scale` image
// pixels wide (stb_easy_font, ~7 px tall at scale 1). Clipped to the image.
void draw_text(Image& image, int x, int y, const std::string& text, int scale, const Rgba8& color);
// Width in pixels draw_text() needs for `text`.
int text_width(const std::string& text, int scale);

// A vertical colour bar at the right edge: the map from range.min (bottom) to range.max
// (top), its end and middle values printed beside it, and `title` above.
void draw_color_bar(Image& image, const ScalarRange& range, ColorMapKind map,
                    const std::string& title);

// Value printed on a colour bar: 3 significant digits.
std::string format_value(double v);

}  // namespace blendmetric::render
