// Small private helpers of the render module: compiling and linking GLSL ES programs with their
// info logs in the error, and turning glGetError into an exception that names the step.
#pragma once

#include <GLES3/gl32.h>

#include <string>

namespace handpose::gl {

// Compiles and links a program from vertex and fragment (or a single compute) shader sources.
GLuint LinkProgram(const std::string& vertex_source, const std::string& fragment_source, const std::string& name);
GLuint LinkComputeProgram(const std::string& compute_source, const std::string& name);

// Throws Error("render: <step>: GL error 0x...") if the GL reports an error.
void CheckGl(const char* step);

}  // namespace handpose::gl
