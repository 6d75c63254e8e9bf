// The one exception type for bad user input. Its message is a single line that names
// the file and line (or the field) at fault; the CLI prints it and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace blendmetric {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "<file>:<line>: <what>" (line <= 0 leaves the line out).
  InputError(const std::string& file, long line, const std::string& what);
};

}  // namespace blendmetric
