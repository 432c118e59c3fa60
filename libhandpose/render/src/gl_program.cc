#include "gl_program.h"

#include <sstream>
#include <vector>

#include "handpose/core/error.h"

namespace handpose::gl {
namespace {

GLuint Compile(GLenum type, const std::string& source, const std::string& name) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw Error("render: shader '" + name + "' does not compile: " + std::string(log.data()));
  }
  return shader;
}

GLuint Link(const std::vector<GLuint>& shaders, const std::string& name) {
  const GLuint program = glCreateProgram();
  for (GLuint shader : shaders) glAttachShader(program, shader);
  glLinkProgram(program);
  for (GLuint shader : shaders) glDeleteShader(shader);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throw Error("render: program '" + name + "' does not link: " + std::string(log.data()));
  }
  return program;
}

}  // namespace

GLuint LinkProgram(const std::string& vertex_source, const std::string& fragment_source, const std::string& name) {
  return Link({Compile(GL_VERTEX_SHADER, vertex_source, name), Compile(GL_FRAGMENT_SHADER, fragment_source, name)}, name);
}

GLuint LinkComputeProgram(const std::string& compute_source, const std::string& name) {
  return Link({Compile(GL_COMPUTE_SHADER, compute_source, name)}, name);
}

void CheckGl(const char* step) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    std::ostringstream text;
    text << "render: " << step << ": GL error 0x" << std::hex << error;
    throw Error(text.str());
  }
}

}  // namespace handpose::gl
