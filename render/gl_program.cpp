#include "render/gl_program.h"
#include "render/render_error.h"

#include <glad/gl.h>

#include <string>

namespace dfpbf::render {

namespace {

GLuint compile(const std::string& what, GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw RenderError("shader " + what + " does not compile:\n" + log);
  }
  return s;
}

}  // namespace

GlProgram::GlProgram(const char* name, const char* vertex_source, const char* fragment_source) {
  const std::string n(name);
  GLuint vs = compile(n + ".vert", GL_VERTEX_SHADER, vertex_source);
  GLuint fs = 0;
  try {
    fs = compile(n + ".frag", GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(id_, sizeof log, nullptr, log);
    glDeleteProgram(id_);
    id_ = 0;
    throw RenderError("shader program " + n + " does not link:\n" + log);
  }
}

GlProgram::~GlProgram() {
  if (id_) glDeleteProgram(id_);
}

int GlProgram::uniform(const char* name) const { return glGetUniformLocation(id_, name); }

}  // namespace dfpbf::render
