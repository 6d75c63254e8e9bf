// Reading a whole file for the parsers.
#pragma once

#include <filesystem>
#include <string>

namespace blendmetric {

// The bytes of `path`. Throws InputError "<path>: cannot open file" (or "read error").
std::string read_file(const std::filesystem::path& path);

}  // namespace blendmetric
