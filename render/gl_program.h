// A linked GLSL program from vertex and fragment source (needs a current GL context).
#pragma once

#include <string>

namespace dfpbf::render {

class GlProgram {
 public:
  // Throws RenderError with the compiler's log, naming the shader.
  GlProgram(const char* name, const char* vertex_source, const char* fragment_source);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  unsigned id() const { return id_; }
  int uniform(const char* name) const;  // -1 when the program has none of that name

 private:
  unsigned id_ = 0;
};

}  // namespace dfpbf::render
