#include "blendmetric/render/shader_program.h"

#include <stdexcept>
#include <utility>

#include "blendmetric/render/embedded_shaders.h"
#include "blendmetric/render/gl_functions.h"

namespace blendmetric::render {
namespace {

// Throws with the object's info log unless its `status` query says it succeeded.
template <typename GetIv, typename GetLog>
void check_status(unsigned object, GLenum status, GetIv get_iv, GetLog get_log,
                  const std::string& what) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return;
  char log[2048] = {};
  get_log(object, sizeof log, nullptr, log);
  throw std::runtime_error(what + ": " + log);
}

unsigned compile(GLenum type, const std::string& name) {
  const std::string& text = shader_source(name);
  const unsigned s = glCreateShader(type);
  const char* src = text.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  try {
    check_status(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, "shaders/" + name);
  } catch (...) {
    glDeleteShader(s);
    throw;
  }
  return s;
}

}  // namespace

const std::string& shader_source(const std::string& name) {
  for (const auto& s : embedded_shaders()) {
    if (s.path == name) return s.content;
  }
  throw std::out_of_range("no embedded shader " + name);
}

ShaderProgram::ShaderProgram(const std::string& vertex, const std::string& fragment) {
  const unsigned vs = compile(GL_VERTEX_SHADER, vertex);
  const unsigned fs = compile(GL_FRAGMENT_SHADER, fragment);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  try {
    check_status(program_, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog,
                 "linking shaders/" + vertex + " + " + fragment);
  } catch (...) {
    glDeleteProgram(program_);
    program_ = 0;
    throw;
  }
}

ShaderProgram::~ShaderProgram() {
  if (program_ != 0) glDeleteProgram(program_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : program_(std::exchange(other.program_, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
  std::swap(program_, other.program_);
  return *this;
}

void ShaderProgram::use() const { glUseProgram(program_); }

int ShaderProgram::uniform(const char* name) const { return glGetUniformLocation(program_, name); }

}  // namespace blendmetric::render
