// Runs Blendmetric Studio in a GLFW window until it is closed. Dropped files and folders
// are opened; the session is saved on exit.
#pragma once

#include "studio_app.h"

namespace blendmetric::studio {

// Returns the process exit code. Throws std::runtime_error when no window can be opened.
int run_window(const StudioOptions& options);

}  // namespace blendmetric::studio
