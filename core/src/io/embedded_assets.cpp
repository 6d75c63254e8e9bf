#include "blendmetric/io/embedded_assets.h"

namespace blendmetric {

const std::string* find_embedded_asset(const std::string& path) {
  for (const auto& a : embedded_assets()) {
    if (a.path == path) return &a.content;
  }
  return nullptr;
}

}  // namespace blendmetric
