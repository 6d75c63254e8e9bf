#include "blendmetric/render/image_annotation.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "blendmetric/report/colormap.h"

namespace blendmetric::render {
namespace {

void fill_rect(Image& image, int x0, int y0, int x1, int y1, const Rgba8& c) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  const float a = c[3] / 255.0f;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
      for (int k = 0; k < 3; ++k)
        p[k] =
            static_cast<std::uint8_t>(std::lround(p[k] * (1 - a) + c[static_cast<size_t>(k)] * a));
      p[3] = std::max(p[3], c[3]);
    }
  }
}

// The quads stb_easy_font emits for `text` at the origin, as (x0, y0, x1, y1) font pixels.
std::vector<std::array<float, 4>> text_quads(const std::string& text) {
  // Each quad is 4 vertices of x, y, z and a colour: 64 bytes.
  std::vector<char> buffer(text.size() * 1024 + 64);  // up to 16 segments a glyph
  std::string copy = text;
  unsigned char c[4] = {255, 255, 255, 255};
  const int n =
      stb_easy_font_print(0, 0, copy.data(), c, buffer.data(), static_cast<int>(buffer.size()));
  std::vector<std::array<float, 4>> quads(static_cast<size_t>(n));
  for (int q = 0; q < n; ++q) {
    const float* v = reinterpret_cast<const float*>(buffer.data() + static_cast<size_t>(q) * 64);
    quads[static_cast<size_t>(q)] = {v[0], v[1], v[8], v[9]};  // corners 0 and 2
  }
  return quads;
}

}  // namespace

void draw_text(Image& image, int x, int y, const std::string& text, int scale, const Rgba8& color) {
  for (const auto& q : text_quads(text)) {
    fill_rect(image, x + static_cast<int>(std::lround(q[0] * scale)),
              y + static_cast<int>(std::lround(q[1] * scale)),
              x + static_cast<int>(std::lround(q[2] * scale)),
              y + static_cast<int>(std::lround(q[3] * scale)), color);
  }
}

int text_width(const std::string& text, int scale) {
  float right = 0;
  for (const auto& q : text_quads(text)) right = std::max(right, q[2]);
  return static_cast<int>(std::ceil(right)) * scale;
}

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void draw_color_bar(Image& image, const ScalarRange& range, ColorMapKind map,
                    const std::string& title) {
  const int scale = image.height >= 480 ? 2 : 1;
  const int bar_w = std::max(8, image.width / 40);
  const int bar_h = image.height / 2;
  const std::vector<std::string> labels = color_bar_labels(range);
  int label_w = 0;
  for (const auto& l : labels) label_w = std::max(label_w, text_width(l, scale));
  const int margin = 6 * scale;
  const int x0 = image.width - margin - label_w - margin / 2 - bar_w;
  const int y0 = (image.height - bar_h) / 2;
  const Rgba8 ink{30, 30, 34, 255};
  const Rgba8 backdrop{255, 255, 255, 170};
  fill_rect(image, x0 - margin, y0 - margin - 10 * scale, image.width - margin / 2,
            y0 + bar_h + margin, backdrop);
  const int text_h = 7 * scale;
  if (range.flat) {
    // Nothing to tell apart: one swatch of the colour the whole face has, and its label.
    const Rgb c = map == ColorMapKind::kViridis ? viridis(0.0) : diverging(0.5);
    const int sy = y0 + bar_h / 2 - bar_w / 2;
    fill_rect(image, x0, sy, x0 + bar_w, sy + bar_w, {c[0], c[1], c[2], 255});
    draw_text(image, x0 + bar_w + margin / 2, y0 + bar_h / 2 - text_h / 2, labels[0], scale, ink);
  } else {
    for (int y = 0; y < bar_h; ++y) {
      const double t = 1.0 - y / std::max(1.0, bar_h - 1.0);
      const Rgb c = map == ColorMapKind::kViridis ? viridis(t) : diverging(t);
      fill_rect(image, x0, y0 + y, x0 + bar_w, y0 + y + 1, {c[0], c[1], c[2], 255});
    }
    const int ys[3] = {y0, y0 + bar_h / 2 - text_h / 2, y0 + bar_h - text_h};
    for (int i = 0; i < 3; ++i)
      draw_text(image, x0 + bar_w + margin / 2, ys[i], labels[static_cast<size_t>(i)], scale, ink);
  }
  const int tw = text_width(title, scale);
  draw_text(image, std::max(0, std::min(x0, image.width - margin / 2 - tw)),
            y0 - margin / 2 - 8 * scale, title, scale, ink);
}

}  // namespace blendmetric::render
