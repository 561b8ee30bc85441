#include "render/gl_program.h"
#include "render/render_error.h"

#include <glad/gl.h>

#include <string>

namespace dfpbf::render {

namespace {

// The GL entry points that query, log and delete one kind of object (shaders or programs,
// whose entry points share their signatures).
struct GlObjectCalls {
  PFNGLGETSHADERIVPROC get_iv;
  PFNGLGETSHADERINFOLOGPROC get_info_log;
  PFNGLDELETESHADERPROC destroy;
};

// Throws RenderError (`failure` and the driver's log) when `status` of `object` is not set,
// deleting the object first.
void expect_status(GLuint object, GLenum status, const GlObjectCalls& calls, const std::string& failure) {
  GLint ok = 0;
  calls.get_iv(object, status, &ok);
  if (ok) return;
  char log[4096] = {0};
  calls.get_info_log(object, sizeof log, nullptr, log);
  calls.destroy(object);
  throw RenderError(failure + ":\n" + log);
}

GLuint compile(const std::string& what, GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  expect_status(s, GL_COMPILE_STATUS, {glGetShaderiv, glGetShaderInfoLog, glDeleteShader},
                "shader " + what + " does not compile");
  return s;
}

}  // namespace

std::string with_include(const char* source, const char* included) {
  std::string s(source);
  const std::size_t line_end = s.rfind("#version", 0) == 0 ? s.find('\n') : std::string::npos;
  const std::size_t at = line_end == std::string::npos ? 0 : line_end + 1;
  return s.insert(at, std::string(included) + "\n");
}

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw RenderError(std::string("OpenGL error ") + std::to_string(e) + " in " + where);
}

void bind_texture_unit(int unit, unsigned texture, const GlProgram& program, const char* name) {
  glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_2D, texture);
  glUniform1i(program.uniform(name), unit);
}

GlProgram::GlProgram(const char* name, const char* vertex_source, const char* fragment_source) {
  const std::string n(name);
  GLuint shaders[2] = {compile(n + ".vert", GL_VERTEX_SHADER, vertex_source), 0};
  try {
    shaders[1] = compile(n + ".frag", GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(shaders[0]);
    throw;
  }
  link(n, shaders, 2);
}

GlProgram::GlProgram(const char* name, const char* compute_source) {
  const std::string n(name);
  const GLuint shader = compile(n + ".comp", GL_COMPUTE_SHADER, compute_source);
  link(n, &shader, 1);
}

// Links the compiled shaders into the program and deletes them.
void GlProgram::link(const std::string& name, const unsigned* shaders, int count) {
  const GLuint program = glCreateProgram();
  for (int k = 0; k < count; ++k) glAttachShader(program, shaders[k]);
  glLinkProgram(program);
  for (int k = 0; k < count; ++k) glDeleteShader(shaders[k]);
  expect_status(program, GL_LINK_STATUS, {glGetProgramiv, glGetProgramInfoLog, glDeleteProgram},
                "shader program " + name + " does not link");
  id_ = program;
}

GlProgram::~GlProgram() {
  if (id_) glDeleteProgram(id_);
}

int GlProgram::uniform(const char* name) const { return glGetUniformLocation(id_, name); }

}  // namespace dfpbf::render
