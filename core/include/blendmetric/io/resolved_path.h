// One spelling per file: comparing and remembering paths whatever way a user typed them.
#pragma once

#include <filesystem>

namespace blendmetric {

// `p` absolute, with the symlinks of its existing part resolved and "." and ".." folded
// (weakly_canonical): "face", "./face/" and "/home/me/face" give one path. Falls back to
// the lexically normal form when the file system cannot answer.
std::filesystem::path resolved_path(const std::filesystem::path& p);

}  // namespace blendmetric
