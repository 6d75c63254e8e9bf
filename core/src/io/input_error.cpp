#include "blendmetric/io/input_error.h"

namespace blendmetric {

static std::string format_location(const std::string& file, long line, const std::string& what) {
  std::string out;
  out.reserve(file.size() + what.size() + 24);
  out.append(file);
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ").append(what);
  return out;
}

InputError::InputError(const std::string& file, long line, const std::string& what)
    : std::runtime_error(format_location(file, line, what)) {}

}  // namespace blendmetric
