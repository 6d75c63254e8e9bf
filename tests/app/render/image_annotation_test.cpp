#include "blendmetric/render/image_annotation.h"

#include <gtest/gtest.h>

namespace blendmetric::render {
namespace {

Image blank(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(static_cast<size_t>(w) * h * 4, 255);
  return img;
}

// Columns of `img` holding a non-white pixel: first and last.
std::pair<int, int> inked_columns(const Image& img) {
  int lo = img.width, hi = -1;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.pixel(x, y)[0] < 128) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  }
  return {lo, hi};
}

TEST(ImageAnnotation, TextIsDrawnWholeAndMeasuredByItsInk) {
  // Every glyph drawn, however many segments: each extra digit widens the text.
  EXPECT_GT(text_width("0.00138", 2), text_width("0.0013", 2));
  EXPECT_GT(text_width("888888888888", 1), 1.9 * text_width("888888", 1));  // 8: the most segments
  Image img = blank(200, 40);
  draw_text(img, 10, 10, "8.88e-05", 2, {0, 0, 0, 255});
  const auto [lo, hi] = inked_columns(img);
  EXPECT_EQ(lo, 10);
  EXPECT_NEAR(hi + 1 - lo, text_width("8.88e-05", 2), 2);
}

TEST(ImageAnnotation, ColorBarPrintsItsRangeInsideTheImage) {
  Image img = blank(300, 300);
  draw_color_bar(img, {-0.00125, 0.00125}, ColorMapKind::kDiverging, "k_mean");
  const auto [lo, hi] = inked_columns(img);
  EXPECT_GT(lo, 150);      // at the right edge
  EXPECT_LT(hi, 300 - 1);  // and nothing cut off
  EXPECT_EQ(format_value(-0.00125), "-0.00125");
  EXPECT_EQ(format_value(1234.5), "1.23e+03");
}

}  // namespace
}  // namespace blendmetric::render
