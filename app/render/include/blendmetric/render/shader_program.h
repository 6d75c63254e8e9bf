// A linked GLSL program from two of the embedded shader sources (shaders/*.vert|frag).
#pragma once

#include <string>

namespace blendmetric::render {

class ShaderProgram {
 public:
  ShaderProgram() = default;
  // Compiles and links shaders/<vertex> and shaders/<fragment>; throws
  // std::runtime_error with the file name and the driver's log on failure.
  ShaderProgram(const std::string& vertex, const std::string& fragment);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& other) noexcept;
  ShaderProgram& operator=(ShaderProgram&& other) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const;
  // Uniform location, -1 if the program has none of that name (the driver may drop
  // unused ones).
  int uniform(const char* name) const;
  unsigned id() const { return program_; }

 private:
  unsigned program_ = 0;
};

// The text of an embedded shader file (e.g. "mesh.frag"); throws std::out_of_range.
const std::string& shader_source(const std::string& name);

}  // namespace blendmetric::render
