#include "render/point_renderer.h"
#include "render/colour_map.h"
#include "render/embedded_shaders.h"
#include "render/gl_program.h"
#include "render/render_error.h"

#include <glad/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cstring>
#include <string>

namespace dfpbf::render {

namespace {

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw RenderError(std::string("OpenGL error ") + std::to_string(e) + " in " + where);
}

}  // namespace

struct PointRenderer::Gl {
  GlProgram points{"points", shaders::points_vert, shaders::points_frag};
  GlProgram lines{"lines", shaders::lines_vert, shaders::lines_frag};
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_colour = 0;
  GLuint point_vao = 0, position_vbo = 0, speed_vbo = 0;
  GLuint line_vao = 0, line_vbo = 0;
  GlProgram overlay{"overlay", shaders::overlay_vert, shaders::overlay_frag};
  GLuint overlay_vao = 0, overlay_vbo = 0;
  GLuint pbo[kReadBackSlots] = {};
  int pbo_next = 0;     // the slot the next start_read_back() uses
  int pbo_pending = 0;  // slots started and not yet collected (the oldest is pbo_next - pending)
  int samples = 1;
  std::size_t capacity = 0;  // particles the VBOs hold
};

PointRenderer::PointRenderer(int width, int height) : width_(width), height_(height) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size)
    throw RenderError("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is not possible (1 to " + std::to_string(max_size) + " pixels a side)");
  gl_ = std::make_unique<Gl>();
  Gl& g = *gl_;
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  g.samples = std::clamp(max_samples, 1, 4);

  glGenRenderbuffers(1, &g.msaa_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, g.msaa_colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, g.samples, GL_RGBA8, width, height);
  glGenRenderbuffers(1, &g.msaa_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, g.msaa_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, g.samples, GL_DEPTH_COMPONENT24, width, height);
  glGenFramebuffers(1, &g.msaa_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.msaa_colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.msaa_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("the multisampled framebuffer is incomplete");

  glGenRenderbuffers(1, &g.resolve_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, g.resolve_colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glGenFramebuffers(1, &g.resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.resolve_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.resolve_colour);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("the resolve framebuffer is incomplete");

  glGenVertexArrays(1, &g.point_vao);
  glBindVertexArray(g.point_vao);
  glGenBuffers(1, &g.position_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.position_vbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glGenBuffers(1, &g.speed_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.speed_vbo);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
  glEnableVertexAttribArray(1);

  glGenVertexArrays(1, &g.line_vao);
  glBindVertexArray(g.line_vao);
  glGenBuffers(1, &g.line_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
  glBufferData(GL_ARRAY_BUFFER, 24 * 3 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);

  glGenVertexArrays(1, &g.overlay_vao);
  glBindVertexArray(g.overlay_vao);
  glGenBuffers(1, &g.overlay_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.overlay_vbo);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  glEnableVertexAttribArray(1);
  glBindVertexArray(0);

  glGenBuffers(kReadBackSlots, g.pbo);
  for (GLuint b : g.pbo) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, b);
    glBufferData(GL_PIXEL_PACK_BUFFER, static_cast<GLsizeiptr>(width) * height * 4, nullptr, GL_STREAM_READ);
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  check_gl("PointRenderer set-up");
}

PointRenderer::~PointRenderer() {
  if (!gl_) return;
  Gl& g = *gl_;
  glDeleteBuffers(1, &g.position_vbo);
  glDeleteBuffers(1, &g.speed_vbo);
  glDeleteBuffers(1, &g.line_vbo);
  glDeleteBuffers(1, &g.overlay_vbo);
  glDeleteVertexArrays(1, &g.overlay_vao);
  glDeleteBuffers(kReadBackSlots, g.pbo);
  glDeleteVertexArrays(1, &g.point_vao);
  glDeleteVertexArrays(1, &g.line_vao);
  glDeleteFramebuffers(1, &g.msaa_fbo);
  glDeleteFramebuffers(1, &g.resolve_fbo);
  glDeleteRenderbuffers(1, &g.msaa_colour);
  glDeleteRenderbuffers(1, &g.msaa_depth);
  glDeleteRenderbuffers(1, &g.resolve_colour);
}

int PointRenderer::samples() const { return gl_->samples; }

void PointRenderer::draw(const Camera& camera, const std::vector<Float3>& positions, const std::vector<float>& speed,
                         const RenderBox* container, float particle_radius, float speed_max) {
  if (positions.size() != speed.size())
    throw RenderError("render: " + std::to_string(positions.size()) + " positions but " +
                      std::to_string(speed.size()) + " speeds");
  Gl& g = *gl_;
  const glm::mat4 view = glm::lookAt(glm::vec3(camera.eye[0], camera.eye[1], camera.eye[2]),
                                     glm::vec3(camera.target[0], camera.target[1], camera.target[2]),
                                     glm::vec3(camera.up[0], camera.up[1], camera.up[2]));
  const glm::mat4 proj = glm::perspective(glm::radians(camera.fov_y_deg), static_cast<float>(width_) / height_,
                                          camera.near_plane, camera.far_plane);

  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glViewport(0, 0, width_, height_);
  glClearColor(kBackground[0], kBackground[1], kBackground[2], 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_MULTISAMPLE);

  if (!positions.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, g.position_vbo);
    const std::size_t n = positions.size();
    if (n > g.capacity) {
      glBufferData(GL_ARRAY_BUFFER, n * sizeof(Float3), positions.data(), GL_STREAM_DRAW);
      glBindBuffer(GL_ARRAY_BUFFER, g.speed_vbo);
      glBufferData(GL_ARRAY_BUFFER, n * sizeof(float), speed.data(), GL_STREAM_DRAW);
      g.capacity = n;
    } else {
      glBufferSubData(GL_ARRAY_BUFFER, 0, n * sizeof(Float3), positions.data());
      glBindBuffer(GL_ARRAY_BUFFER, g.speed_vbo);
      glBufferSubData(GL_ARRAY_BUFFER, 0, n * sizeof(float), speed.data());
    }
    const GLuint p = g.points.id();
    glUseProgram(p);
    glUniformMatrix4fv(g.points.uniform("u_view"), 1, GL_FALSE, glm::value_ptr(view));
    glUniformMatrix4fv(g.points.uniform("u_proj"), 1, GL_FALSE, glm::value_ptr(proj));
    glUniform1f(g.points.uniform("u_radius"), particle_radius);
    glUniform1f(g.points.uniform("u_viewport_height"), static_cast<float>(height_));
    glUniform2f(g.points.uniform("u_viewport"), static_cast<float>(width_), static_cast<float>(height_));
    glUniform1f(g.points.uniform("u_speed_max"), speed_max);
    glUniform3fv(g.points.uniform("u_stops"), kColourStops, colour_stops()[0].data());
    glEnable(GL_PROGRAM_POINT_SIZE);
    glBindVertexArray(g.point_vao);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(n));
  }

  if (container) {
    const Float3& a = container->min;
    const Float3& b = container->max;
    const float c[8][3] = {{a[0], a[1], a[2]}, {b[0], a[1], a[2]}, {b[0], b[1], a[2]}, {a[0], b[1], a[2]},
                           {a[0], a[1], b[2]}, {b[0], a[1], b[2]}, {b[0], b[1], b[2]}, {a[0], b[1], b[2]}};
    const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                              {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    float v[24][3];
    for (int e = 0; e < 12; ++e)
      for (int k = 0; k < 3; ++k) {
        v[2 * e][k] = c[edges[e][0]][k];
        v[2 * e + 1][k] = c[edges[e][1]][k];
      }
    glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof v, v);
    glUseProgram(g.lines.id());
    const glm::mat4 vp = proj * view;
    glUniformMatrix4fv(g.lines.uniform("u_view_proj"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform3fv(g.lines.uniform("u_colour"), 1, kContainerColour.data());
    glBindVertexArray(g.line_vao);
    glDrawArrays(GL_LINES, 0, 24);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  resolve();
  check_gl("PointRenderer::draw");
}

void PointRenderer::resolve() {
  Gl& g = *gl_;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolve_fbo);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

void PointRenderer::draw_overlay(const std::vector<float>& triangles) {
  if (triangles.empty()) return;
  Gl& g = *gl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glViewport(0, 0, width_, height_);
  glDisable(GL_DEPTH_TEST);
  glBindBuffer(GL_ARRAY_BUFFER, g.overlay_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size() * sizeof(float)), triangles.data(),
               GL_STREAM_DRAW);
  glUseProgram(g.overlay.id());
  glUniform2f(g.overlay.uniform("u_viewport"), static_cast<float>(width_), static_cast<float>(height_));
  glBindVertexArray(g.overlay_vao);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(triangles.size() / 5));
  glBindVertexArray(0);
  glUseProgram(0);
  glEnable(GL_DEPTH_TEST);
  resolve();
  check_gl("PointRenderer::draw_overlay");
}

void PointRenderer::read_pixels(std::vector<uint8_t>& rgba) {
  rgba.resize(static_cast<std::size_t>(width_) * height_ * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  check_gl("PointRenderer::read_pixels");
}

int PointRenderer::pending_read_backs() const { return gl_->pbo_pending; }

bool PointRenderer::start_read_back() {
  Gl& g = *gl_;
  if (g.pbo_pending == kReadBackSlots) return false;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, g.pbo[g.pbo_next]);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);  // into the buffer object
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  g.pbo_next = (g.pbo_next + 1) % kReadBackSlots;
  ++g.pbo_pending;
  check_gl("PointRenderer::start_read_back");
  return true;
}

bool PointRenderer::collect_read_back(std::vector<uint8_t>& rgba) {
  Gl& g = *gl_;
  if (g.pbo_pending == 0) return false;
  const int slot = (g.pbo_next - g.pbo_pending + kReadBackSlots) % kReadBackSlots;
  const std::size_t bytes = static_cast<std::size_t>(width_) * height_ * 4;
  rgba.resize(bytes);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, g.pbo[slot]);
  const void* p = glMapBufferRange(GL_PIXEL_PACK_BUFFER, 0, static_cast<GLsizeiptr>(bytes), GL_MAP_READ_BIT);
  if (!p) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    throw RenderError("cannot map the read-back buffer");
  }
  std::memcpy(rgba.data(), p, bytes);
  glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  --g.pbo_pending;
  check_gl("PointRenderer::collect_read_back");
  return true;
}

}  // namespace dfpbf::render
