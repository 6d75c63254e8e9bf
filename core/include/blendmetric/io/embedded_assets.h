// Files from assets/ (presets, metrics) compiled into the library.
#pragma once

#include <string>
#include <vector>

namespace blendmetric {

struct EmbeddedAsset {
  std::string path;  // relative to assets/, e.g. "presets/facs-emotions.json"
  std::string content;
};

const std::vector<EmbeddedAsset>& embedded_assets();
// Content of an embedded asset, or nullptr.
const std::string* find_embedded_asset(const std::string& path);

}  // namespace blendmetric
