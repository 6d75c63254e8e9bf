// Image sizes as users type them ("1280x720"), parsed without overflow.
#pragma once

#include <string>

namespace blendmetric::render {

struct ImageSize {
  int width = 0, height = 0;
};

// Parses "WxH" with each side in [min_side, max_side]. Throws InputError naming `field`
// for anything else (signs, other separators, trailing text, values that do not fit).
ImageSize parse_image_size(const std::string& text, int min_side, int max_side,
                           const std::string& field);

}  // namespace blendmetric::render
