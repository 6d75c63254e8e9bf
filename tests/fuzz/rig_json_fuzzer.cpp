// rig.json in a folder with a small neutral and one target (bases, targets, regions,
// feature region, landmarks, derive presets).
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/rig_io.h"
#include "fuzz_target.h"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("blendmetric-fuzz-rig-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    const char* tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
    std::ofstream(d / "neutral.obj") << tri;
    std::ofstream(d / "a.obj") << "v 0 0 0.1\nv 1 0 0\nv 0 1 0\nv 1 1 0.2\nf 1 2 3\nf 2 4 3\n";
    return d;
  }();
  return dir;
}

}  // namespace

BLENDMETRIC_FUZZ_TARGET({
  std::ofstream(folder() / "rig.json", std::ios::binary | std::ios::trunc) << text;
  try {
    blendmetric::load_rig(folder());
  } catch (const blendmetric::InputError&) {
  }
})
