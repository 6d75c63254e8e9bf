#include "blendmetric/render/image.h"

#include <stb_image_write.h>

#include <stdexcept>

#include "blendmetric/io/atomic_file.h"

namespace blendmetric::render {

std::string encode_png(const Image& image) {
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 4, image.rgba.data(),
                              image.width * 4)) {
    throw std::runtime_error("PNG encoding failed");
  }
  return bytes;
}

void write_png(const std::string& path, const Image& image) {
  const std::string bytes = encode_png(image);
  write_file_atomically(path, [&](std::ostream& o) {
    o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace blendmetric::render
