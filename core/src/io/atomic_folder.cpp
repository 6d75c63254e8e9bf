#include "blendmetric/io/atomic_folder.h"

#include <unistd.h>

#include <string>

#include "blendmetric/io/input_error.h"

namespace fs = std::filesystem;

namespace blendmetric {

void write_folder_atomically(const fs::path& folder,
                             const std::function<void(const fs::path&)>& write,
                             const std::function<bool(const fs::path&)>& may_replace) {
  const bool occupied = fs::exists(folder) && (!fs::is_directory(folder) || !fs::is_empty(folder));
  if (occupied && !(may_replace && fs::is_directory(folder) && may_replace(folder))) {
    throw InputError(folder.string(), 0, "output folder exists and is not empty");
  }
  const fs::path parent = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  fs::create_directories(parent);
  const fs::path temp =
      parent / (folder.filename().string() + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(temp);
  fs::create_directories(temp);
  try {
    write(temp);
    if (fs::exists(folder)) fs::remove_all(folder);
    fs::rename(temp, folder);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(temp, ec);
    throw;
  }
}

}  // namespace blendmetric
