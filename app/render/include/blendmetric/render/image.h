// An 8-bit RGBA image, top row first, and PNG writing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace blendmetric::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top

  const std::uint8_t* pixel(int x, int y) const {
    return &rgba[(static_cast<size_t>(y) * width + x) * 4];
  }
};

// Encodes `image` as PNG bytes.
std::string encode_png(const Image& image);
// Writes `image` to `path` atomically (temporary file, then rename).
void write_png(const std::string& path, const Image& image);

}  // namespace blendmetric::render
