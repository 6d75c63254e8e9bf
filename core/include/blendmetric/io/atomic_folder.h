// Atomic folder output: a folder of results is written into a temporary sibling and
// renamed onto the target only when complete, so a failed run leaves no partial folder.
#pragma once

#include <filesystem>
#include <functional>

namespace blendmetric {

// Calls `write(temp)` with an empty temporary folder beside `folder`, then renames it
// onto `folder`. `folder` must not exist or be empty, unless `may_replace(folder)`
// returns true (then the old folder is removed just before the rename). On an exception
// the temporary folder is removed and the exception propagates. Throws InputError
// naming the folder when it exists, is not empty and may not be replaced.
void write_folder_atomically(
    const std::filesystem::path& folder,
    const std::function<void(const std::filesystem::path& temp)>& write,
    const std::function<bool(const std::filesystem::path&)>& may_replace = {});

}  // namespace blendmetric
