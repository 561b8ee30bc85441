#include "render/point_renderer.h"
#include "render/camera_matrices.h"
#include "render/colour_map.h"
#include "render/embedded_shaders.h"
#include "render/gl_program.h"
#include "render/lighting.h"
#include "render/render_error.h"

#include <glad/gl.h>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <string>

namespace dfpbf::render {

struct PointRenderer::Gl {
  GlProgram points{"points", with_include(shaders::points_vert, shaders::sphere_bounds_glsl).c_str(),
                   shaders::points_frag};
  GlProgram lines{"lines", shaders::lines_vert, shaders::lines_frag};
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_colour = 0;
  GLuint point_vao = 0, particle_vbo = 0;  // fluid: x, y, z, speed a particle
  GLuint body_vao = 0, body_vbo = 0;       // bodies: the same layout, speed unused
  GLuint line_vao = 0, line_vbo = 0;
  GlProgram overlay{"overlay", shaders::overlay_vert, shaders::overlay_frag};
  GLuint overlay_vao = 0, overlay_vbo = 0;
  GLuint pbo[kReadBackSlots] = {};
  int pbo_next = 0;     // the slot the next start_read_back() uses
  int pbo_pending = 0;  // slots started and not yet collected (the oldest is pbo_next - pending)
  // GPU timing: one GL_TIME_ELAPSED query a read-back slot, so that a frame's time travels
  // with its pixels and is read when they are (no extra wait).
  GLuint query[kReadBackSlots] = {};
  int timing_slot = -1;                    // the query running, or last ended and not yet bound
  bool timing_running = false;
  bool slot_timed[kReadBackSlots] = {};
  int samples = 1;
  std::size_t capacity = 0;       // particles the fluid buffer holds
  std::size_t body_count = 0;
  glm::mat4 view{1.0f}, proj{1.0f};
  std::unique_ptr<WaterRenderer> water;  // made by the first draw in the water style
};

namespace {

GLuint make_point_vao(GLuint& vbo) {
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glVertexAttribPointer(0, PointRenderer::kFloatsPerParticle, GL_FLOAT, GL_FALSE,
                        PointRenderer::kFloatsPerParticle * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  return vao;
}

double query_ms(GLuint q) {
  GLuint64 ns = 0;
  glGetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
  return static_cast<double>(ns) * 1e-6;
}

}  // namespace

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

  g.point_vao = make_point_vao(g.particle_vbo);
  g.body_vao = make_point_vao(g.body_vbo);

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
  glGenQueries(kReadBackSlots, g.query);
  check_gl("PointRenderer set-up");
}

PointRenderer::~PointRenderer() {
  if (!gl_) return;
  const Gl& g = *gl_;
  // Every GL object of the renderer, one delete call a kind.
  static_assert(kReadBackSlots == 2, "the read-back buffers are listed by hand below");
  const GLuint buffers[] = {g.particle_vbo, g.body_vbo, g.line_vbo, g.overlay_vbo, g.pbo[0], g.pbo[1]};
  const GLuint vertex_arrays[] = {g.point_vao, g.body_vao, g.line_vao, g.overlay_vao};
  const GLuint framebuffers[] = {g.msaa_fbo, g.resolve_fbo};
  const GLuint renderbuffers[] = {g.msaa_colour, g.msaa_depth, g.resolve_colour};
  glDeleteQueries(kReadBackSlots, g.query);
  glDeleteBuffers(static_cast<GLsizei>(std::size(buffers)), buffers);
  glDeleteVertexArrays(static_cast<GLsizei>(std::size(vertex_arrays)), vertex_arrays);
  glDeleteFramebuffers(static_cast<GLsizei>(std::size(framebuffers)), framebuffers);
  glDeleteRenderbuffers(static_cast<GLsizei>(std::size(renderbuffers)), renderbuffers);
}

int PointRenderer::samples() const { return gl_->samples; }

bool PointRenderer::ensure_particle_capacity(std::size_t count) {
  Gl& g = *gl_;
  if (count <= g.capacity) return false;
  // Room for growth, so that a run whose particle count creeps up does not reallocate often.
  const std::size_t capacity = std::max<std::size_t>(count, g.capacity + g.capacity / 4);
  glBindBuffer(GL_ARRAY_BUFFER, g.particle_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity * kFloatsPerParticle * sizeof(float)), nullptr,
               GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  check_gl("PointRenderer::ensure_particle_capacity");
  g.capacity = capacity;
  return true;
}

std::size_t PointRenderer::particle_capacity() const { return gl_->capacity; }
unsigned PointRenderer::particle_buffer() const { return gl_->particle_vbo; }

void PointRenderer::upload_particles(const float* xyzs, std::size_t count) {
  if (count == 0) return;
  ensure_particle_capacity(count);
  glBindBuffer(GL_ARRAY_BUFFER, gl_->particle_vbo);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(count * kFloatsPerParticle * sizeof(float)), xyzs);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  check_gl("PointRenderer::upload_particles");
}

void PointRenderer::pack(const std::vector<Vec3>& positions, const float* speed, std::vector<float>& packed) {
  packed.resize(positions.size() * kFloatsPerParticle);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    float* p = packed.data() + kFloatsPerParticle * i;
    p[0] = positions[i].x;
    p[1] = positions[i].y;
    p[2] = positions[i].z;
    p[3] = speed ? speed[i] : 0.0f;
  }
}

void PointRenderer::upload_bodies(const std::vector<Vec3>& positions) {
  Gl& g = *gl_;
  std::vector<float> packed;
  pack(positions, nullptr, packed);
  glBindBuffer(GL_ARRAY_BUFFER, g.body_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(packed.size() * sizeof(float)), packed.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  g.body_count = positions.size();
  check_gl("PointRenderer::upload_bodies");
}

void PointRenderer::draw_points(unsigned vao, std::size_t count, float radius, const Rgb* fixed_colour,
                                const ParticleStyle& style) {
  Gl& g = *gl_;
  glUseProgram(g.points.id());
  glUniformMatrix4fv(g.points.uniform("u_view"), 1, GL_FALSE, glm::value_ptr(g.view));
  glUniformMatrix4fv(g.points.uniform("u_proj"), 1, GL_FALSE, glm::value_ptr(g.proj));
  glUniform1f(g.points.uniform("u_radius"), radius);
  glUniform2f(g.points.uniform("u_viewport"), static_cast<float>(width_), static_cast<float>(height_));
  glUniform3fv(g.points.uniform("u_light"), 1, kLightTowardsView.data());
  glUniform1f(g.points.uniform("u_speed_min"), style.speed_min);
  glUniform1f(g.points.uniform("u_speed_max"), style.speed_max);
  glUniform3fv(g.points.uniform("u_stops"), kColourStops, colour_stops()[0].data());
  glUniform1i(g.points.uniform("u_fixed_colour_on"), fixed_colour ? 1 : 0);
  if (fixed_colour) glUniform3fv(g.points.uniform("u_fixed_colour"), 1, fixed_colour->data());
  glEnable(GL_PROGRAM_POINT_SIZE);
  glBindVertexArray(vao);
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(count));
}

void PointRenderer::draw(const Camera& camera, std::size_t particle_count, const RenderBox* container,
                         const ParticleStyle& style, const std::function<void()>& draw_solids) {
  Gl& g = *gl_;
  if (particle_count > g.capacity)
    throw RenderError("render: " + std::to_string(particle_count) + " particles asked for, the vertex buffer holds " +
                      std::to_string(g.capacity));
  g.view = view_matrix(camera);
  g.proj = projection_matrix(camera, width_, height_);

  // A slot whose frame is still waiting to be collected keeps its query; the frame drawn while
  // both are busy goes untimed.
  if (g.timing_running) glEndQuery(GL_TIME_ELAPSED);
  g.timing_running = false;
  g.timing_slot = -1;
  if (g.pbo_pending < kReadBackSlots) {
    g.timing_slot = g.pbo_next;
    glBeginQuery(GL_TIME_ELAPSED, g.query[g.timing_slot]);
    g.timing_running = true;
  }

  if (style.water) {
    draw_water(camera, particle_count, style, draw_solids);
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
    glViewport(0, 0, width_, height_);
    glClearColor(kBackground[0], kBackground[1], kBackground[2], 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_MULTISAMPLE);
    if (draw_solids) {
      draw_solids();
      glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);  // in case it bound another
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
    }
    if (particle_count > 0) draw_points(g.point_vao, particle_count, style.radius, nullptr, style);
    if (g.body_count > 0) draw_points(g.body_vao, g.body_count, style.body_radius, &style.body_colour, style);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  if (container) draw_container(*container);
  glBindVertexArray(0);
  glUseProgram(0);
  resolve();
  check_gl("PointRenderer::draw");
}

// The water style: what lies behind the water (sky, walls, bodies) into the water renderer's
// background, then the water over it into the multisampled framebuffer.
void PointRenderer::draw_water(const Camera& camera, std::size_t particle_count, const ParticleStyle& style, const std::function<void()>& draw_solids) {
  Gl& g = *gl_;
  if (!g.water) g.water = std::make_unique<WaterRenderer>(width_, height_);
  g.water->set_splat_mode(style.water_splat);
  g.water->draw_background(camera, &style.room);
  if (draw_solids) {
    draw_solids();
    g.water->bind_background();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
  }
  if (g.body_count > 0) draw_points(g.body_vao, g.body_count, style.body_radius, &style.body_colour, style);
  g.water->draw_water(camera, g.point_vao, g.particle_vbo, particle_count, style.radius, g.msaa_fbo, style.water_view,
                      SpeedTint{style.water_speed_tint, style.speed_min, style.speed_max});
}

const WaterRenderer* PointRenderer::water() const { return gl_->water.get(); }

void PointRenderer::set_diffuse(const std::vector<float>& xyz_kind_life) {
  water_renderer().set_diffuse(xyz_kind_life);
}

WaterRenderer& PointRenderer::water_renderer() {
  Gl& g = *gl_;
  if (!g.water) g.water = std::make_unique<WaterRenderer>(width_, height_);
  return *g.water;
}

void PointRenderer::draw_container(const RenderBox& container) {
  Gl& g = *gl_;
  const Vec3& a = container.min;
  const Vec3& b = container.max;
  const float c[8][3] = {{a.x, a.y, a.z}, {b.x, a.y, a.z}, {b.x, b.y, a.z}, {a.x, b.y, a.z},
                         {a.x, a.y, b.z}, {b.x, a.y, b.z}, {b.x, b.y, b.z}, {a.x, b.y, b.z}};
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
  const glm::mat4 vp = g.proj * g.view;
  glUniformMatrix4fv(g.lines.uniform("u_view_proj"), 1, GL_FALSE, glm::value_ptr(vp));
  glUniform3fv(g.lines.uniform("u_colour"), 1, kContainerColour.data());
  glBindVertexArray(g.line_vao);
  glDrawArrays(GL_LINES, 0, 24);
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

void PointRenderer::end_frame() {
  Gl& g = *gl_;
  if (!g.timing_running) return;
  glEndQuery(GL_TIME_ELAPSED);
  g.timing_running = false;
  check_gl("PointRenderer::end_frame");
}

double PointRenderer::last_draw_gpu_ms() {
  Gl& g = *gl_;
  end_frame();
  if (g.timing_slot < 0) return std::nan("");
  const double ms = query_ms(g.query[g.timing_slot]);
  check_gl("PointRenderer::last_draw_gpu_ms");
  return ms;
}

bool PointRenderer::start_read_back() {
  Gl& g = *gl_;
  if (g.pbo_pending == kReadBackSlots) return false;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, g.pbo[g.pbo_next]);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);  // into the buffer object
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  end_frame();
  g.slot_timed[g.pbo_next] = g.timing_slot == g.pbo_next;
  g.timing_slot = -1;  // the query now belongs to the slot's frame
  g.pbo_next = (g.pbo_next + 1) % kReadBackSlots;
  ++g.pbo_pending;
  check_gl("PointRenderer::start_read_back");
  return true;
}

bool PointRenderer::collect_read_back(std::vector<uint8_t>& rgba, double* gpu_draw_ms) {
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
  if (gpu_draw_ms) *gpu_draw_ms = g.slot_timed[slot] ? query_ms(g.query[slot]) : std::nan("");
  g.slot_timed[slot] = false;
  --g.pbo_pending;
  check_gl("PointRenderer::collect_read_back");
  return true;
}

}  // namespace dfpbf::render
