// Stimulus images for a perception study: one PNG per expression of a set, all framed
// by the same front-view camera so images differ only by expression.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "blendmetric/render/face_renderer.h"
#include "blendmetric/rig/expression_set.h"

namespace blendmetric::render {

// "<id>.png" for ids made of letters, digits, '-', '_' and '.' (not "." or "..");
// throws InputError naming the id otherwise (ids become file names and URLs).
std::string stimulus_file_name(const std::string& id);

// Renders every expression of `set` into `dir` (which must exist) as
// stimulus_file_name(id), each written atomically, and returns the file names in
// order. `progress(done, total)` is called after each image.
std::vector<std::string> write_stimuli(const Rig& rig, const ExpressionSet& set,
                                       const FaceRenderOptions& options,
                                       const std::filesystem::path& dir,
                                       const std::function<void(int, int)>& progress = {});

}  // namespace blendmetric::render
