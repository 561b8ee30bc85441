// A linked GLSL program from vertex and fragment source, or from compute source (needs a
// current GL context).
#pragma once

#include <string>

namespace dfpbf::render {

// GLSL has no #include: `source` with `included` inserted after its #version line.
std::string with_include(const char* source, const char* included);

// Throws RenderError naming `where` when GL has an error pending.
void check_gl(const char* where);

class GlProgram;
// Binds the 2D texture to texture unit `unit` and points the program's sampler `name` at it
// (the program in use).
void bind_texture_unit(int unit, unsigned texture, const GlProgram& program, const char* name);

class GlProgram {
 public:
  // Throws RenderError with the compiler's log, naming the shader.
  GlProgram(const char* name, const char* vertex_source, const char* fragment_source);
  GlProgram(const char* name, const char* compute_source);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  unsigned id() const { return id_; }
  int uniform(const char* name) const;  // -1 when the program has none of that name

 private:
  void link(const std::string& name, const unsigned* shaders, int count);
  unsigned id_ = 0;
};

}  // namespace dfpbf::render
