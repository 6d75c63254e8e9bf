#include "blendmetric/render/image_size.h"

#include <charconv>

#include "blendmetric/io/input_error.h"

namespace blendmetric::render {

ImageSize parse_image_size(const std::string& text, int min_side, int max_side,
                           const std::string& field) {
  auto fail = [&]() -> ImageSize {
    throw InputError(field + ": '" + text + "' is not WxH with sides of " +
                     std::to_string(min_side) + " to " + std::to_string(max_side) + " pixels");
  };
  const size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 == text.size()) return fail();
  ImageSize s;
  // from_chars takes no sign or space and reports values that do not fit an int.
  const char* b = text.data();
  const char* e = b + text.size();
  auto w = std::from_chars(b, b + x, s.width);
  auto h = std::from_chars(b + x + 1, e, s.height);
  if (w.ec != std::errc() || w.ptr != b + x || h.ec != std::errc() || h.ptr != e) return fail();
  if (s.width < min_side || s.height < min_side || s.width > max_side || s.height > max_side)
    return fail();
  return s;
}

}  // namespace blendmetric::render
