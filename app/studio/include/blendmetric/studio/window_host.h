// Runs Blendmetric Studio in a GLFW window until it is closed. Dropped files and folders
// are opened; the session is saved on exit.
#pragma once

#include "blendmetric/studio/studio_app.h"

namespace blendmetric::studio {

// Opens a width x height window (screen coordinates); with `fit_to_screen` shrunk to the
// primary monitor's work area when that is smaller. Returns the process exit code.
// Throws std::runtime_error when no window can be opened.
int run_window(const StudioOptions& options, int width, int height, bool fit_to_screen);

}  // namespace blendmetric::studio
