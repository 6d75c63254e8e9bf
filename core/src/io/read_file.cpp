#include "blendmetric/io/read_file.h"

#include <fstream>
#include <sstream>

#include "blendmetric/io/input_error.h"

namespace blendmetric {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path))
    throw InputError(path.string(), 0, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), 0, "read error");
  return buffer.str();
}

}  // namespace blendmetric
