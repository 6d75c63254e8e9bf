#include "blendmetric/render/stimuli.h"

#include <algorithm>

#include "blendmetric/io/input_error.h"

namespace blendmetric::render {

std::string stimulus_file_name(const std::string& id) {
  const bool safe =
      !id.empty() && id != "." && id != ".." && std::all_of(id.begin(), id.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '-' || c == '_' || c == '.';
      });
  if (!safe) {
    throw InputError("expression id '" + id +
                     "': stimulus ids may hold only letters, digits, '-', '_' and '.'");
  }
  return id + ".png";
}

std::vector<std::string> write_stimuli(const Rig& rig, const ExpressionSet& set,
                                       const FaceRenderOptions& options,
                                       const std::filesystem::path& dir,
                                       const std::function<void(int, int)>& progress) {
  std::vector<std::string> names;
  names.reserve(static_cast<size_t>(set.size()));
  for (const auto& id : set.ids)
    names.push_back(stimulus_file_name(id));  // all checked before any drawing
  FaceRenderer renderer(rig, options);
  for (int i = 0; i < set.size(); ++i) {
    write_png(dir / names[static_cast<size_t>(i)], renderer.render(set.weights.row(i).transpose()));
    if (progress) progress(i + 1, set.size());
  }
  return names;
}

}  // namespace blendmetric::render
