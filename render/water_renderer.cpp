#include "render/water_renderer.h"
#include "render/camera_matrices.h"
#include "render/embedded_shaders.h"
#include "render/gpu_pass_timer.h"
#include "render/gl_program.h"
#include "render/render_error.h"
#include "render/water_splat.h"

#include <glad/gl.h>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>

namespace dfpbf::render {

namespace {

constexpr float kNoWater = 1e30f;  // the depth of a pixel without water

// Shaders that use the sky (sky.glsl) have no version line of their own: GLSL has no #include.
std::string with_sky(const char* body) { return std::string("#version 450 core\n") + shaders::sky_glsl + body; }

GLuint make_texture(GLenum internal_format, int width, int height) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal_format, width, height);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

GLuint make_framebuffer(GLuint colour, GLuint depth, const char* what) {
  GLuint f = 0;
  glGenFramebuffers(1, &f);
  glBindFramebuffer(GL_FRAMEBUFFER, f);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
  if (depth) glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError(std::string("the water style's ") + what + " framebuffer is incomplete");
  return f;
}

glm::vec3 unit(const std::array<float, 3>& v) { return glm::normalize(glm::vec3(v[0], v[1], v[2])); }

// Particles 2r apart fill pi/6 of the volume with spheres of r; with spheres of `radius` the
// summed chords are the thickness times (4/3 pi radius^3) / (2r)^3: the inverse of that share.
float fill_inverse(float particle_radius, float radius) {
  const float spacing = 2.0f * particle_radius;
  return spacing * spacing * spacing / (4.0f / 3.0f * 3.14159265f * radius * radius * radius);
}

}  // namespace

struct WaterRenderer::Gl {
  GlProgram sky{"sky", shaders::fullscreen_vert, with_sky(shaders::sky_frag).c_str()};
  GlProgram room{"room", shaders::room_vert, shaders::room_frag};
  GlProgram depth{"water_depth", with_include(shaders::points_vert, shaders::sphere_bounds_glsl).c_str(),
                  shaders::water_depth_frag};
  GlProgram thickness{"water_thickness", with_include(shaders::points_vert, shaders::sphere_bounds_glsl).c_str(),
                      shaders::water_thickness_frag};
  GlProgram smooth{"water_smooth", shaders::fullscreen_vert, shaders::water_smooth_frag};
  GlProgram shade{"water_shade", shaders::fullscreen_vert, with_sky(shaders::water_shade_frag).c_str()};
  GlProgram diffuse{"diffuse", shaders::diffuse_vert, shaders::diffuse_frag};
  GLuint scene_colour = 0, scene_depth = 0, raw_depth = 0, tmp_depth = 0, smooth_depth = 0, thickness_tex = 0;
  GLuint scene_fbo = 0, thickness_fbo = 0, depth_fbo = 0, tmp_fbo = 0, smooth_fbo = 0;
  GLuint empty_vao = 0, room_vao = 0, room_vbo = 0;
  GLuint diffuse_vao = 0, diffuse_vbo = 0;
  std::size_t diffuse_count = 0, diffuse_capacity = 0;  // in particles of 4 floats
  glm::mat4 view{1.0f}, proj{1.0f};  // the frame's camera, set by draw_water
  SpeedTint tint;
};

WaterRenderer::WaterRenderer(int width, int height, WaterLook look)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height), look_(look) {
  Gl& g = *gl_;
  g.scene_colour = make_texture(GL_RGBA8, width, height);
  g.scene_depth = make_texture(GL_DEPTH_COMPONENT24, width, height);
  g.raw_depth = make_texture(GL_RG32F, width, height);  // depth and speed
  g.tmp_depth = make_texture(GL_R32F, width, height);
  g.smooth_depth = make_texture(GL_R32F, width, height);
  g.thickness_tex = make_texture(GL_R32F, width, height);
  g.scene_fbo = make_framebuffer(g.scene_colour, g.scene_depth, "background");
  g.thickness_fbo = make_framebuffer(g.thickness_tex, g.scene_depth, "thickness");
  g.depth_fbo = make_framebuffer(g.raw_depth, g.scene_depth, "depth");
  g.tmp_fbo = make_framebuffer(g.tmp_depth, 0, "smoothing");
  g.smooth_fbo = make_framebuffer(g.smooth_depth, 0, "smoothed depth");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  glGenVertexArrays(1, &g.empty_vao);
  glGenVertexArrays(1, &g.room_vao);
  glBindVertexArray(g.room_vao);
  glGenBuffers(1, &g.room_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.room_vbo);
  glBufferData(GL_ARRAY_BUFFER, 36 * 6 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(1);
  glGenVertexArrays(1, &g.diffuse_vao);
  glBindVertexArray(g.diffuse_vao);
  glGenBuffers(1, &g.diffuse_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.diffuse_vbo);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glBindVertexArray(0);
  const char* timed = std::getenv("DFPBF_WATER_PASS_TIMES");
  timed_ = timed && *timed && std::string(timed) != "0";
  check_gl("WaterRenderer set-up");
}

WaterRenderer::~WaterRenderer() {
  if (timer_) std::fprintf(stderr, "water style, GPU time by pass: %s\n", timer_->summary().c_str());
  timer_.reset();
  const Gl& g = *gl_;
  const GLuint textures[] = {g.scene_colour, g.scene_depth, g.raw_depth, g.tmp_depth, g.smooth_depth, g.thickness_tex};
  const GLuint framebuffers[] = {g.scene_fbo, g.thickness_fbo, g.depth_fbo, g.tmp_fbo, g.smooth_fbo};
  const GLuint vertex_arrays[] = {g.empty_vao, g.room_vao, g.diffuse_vao};
  const GLuint buffers[] = {g.room_vbo, g.diffuse_vbo};
  glDeleteTextures(static_cast<GLsizei>(std::size(textures)), textures);
  glDeleteFramebuffers(static_cast<GLsizei>(std::size(framebuffers)), framebuffers);
  glDeleteVertexArrays(static_cast<GLsizei>(std::size(vertex_arrays)), vertex_arrays);
  glDeleteBuffers(static_cast<GLsizei>(std::size(buffers)), buffers);
}

float WaterRenderer::no_water() { return kNoWater; }

namespace {

void set_sky_uniforms(const GlProgram& p, const WaterLook& look) {
  const glm::vec3 sun = unit(look.sun_direction);
  glUniform3fv(p.uniform("u_sun"), 1, glm::value_ptr(sun));
  glUniform3fv(p.uniform("u_sky_zenith"), 1, look.sky_zenith.data());
  glUniform3fv(p.uniform("u_sky_horizon"), 1, look.sky_horizon.data());
  glUniform3fv(p.uniform("u_ground"), 1, look.ground.data());
}

// The box's six faces, two triangles each, counter-clockwise seen from outside, with their
// outward normals: 36 vertices of x, y, z, nx, ny, nz.
void box_faces(const RenderBox& b, float out[36][6]) {
  const float x[2] = {b.min.x, b.max.x}, y[2] = {b.min.y, b.max.y}, z[2] = {b.min.z, b.max.z};
  auto corner = [&](int i, int j, int k) { return glm::vec3(x[i], y[j], z[k]); };
  // Each face as its four corners, counter-clockwise from outside.
  const glm::vec3 faces[6][4] = {
      {corner(0, 0, 0), corner(0, 1, 0), corner(1, 1, 0), corner(1, 0, 0)},  // floor, -z
      {corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1)},  // top, +z
      {corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1)},  // -y
      {corner(0, 1, 0), corner(0, 1, 1), corner(1, 1, 1), corner(1, 1, 0)},  // +y
      {corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0)},  // -x
      {corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1)},  // +x
  };
  int v = 0;
  for (const auto& f : faces) {
    const glm::vec3 n = glm::normalize(glm::cross(f[1] - f[0], f[2] - f[0]));
    for (int k : {0, 1, 2, 0, 2, 3}) {
      for (int c = 0; c < 3; ++c) {
        out[v][c] = f[k][c];
        out[v][3 + c] = n[c];
      }
      ++v;
    }
  }
}

}  // namespace

void WaterRenderer::draw_background(const Camera& camera, const RenderBox* container) {
  // The timer's passes are named by the first frame's splat mode.
  if (timed_ && !timer_) {
    const bool sprites = splat_mode_ == WaterSplatMode::sprites;
    timer_ = std::make_unique<GpuPassTimer>(std::vector<std::string>{"background", sprites ? "thickness" : "splat",
                                                                      sprites ? "depth" : "resolve", "smoothing",
                                                                      "shading", "diffuse"});
  }
  if (timer_) timer_->begin_frame();
  Gl& g = *gl_;
  const glm::mat4 view = view_matrix(camera);
  const glm::mat4 proj = projection_matrix(camera, width_, height_);
  const glm::mat3 view_to_world = glm::transpose(glm::mat3(view));
  glBindFramebuffer(GL_FRAMEBUFFER, g.scene_fbo);
  glViewport(0, 0, width_, height_);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  // The sky behind everything: no depth test, no depth write.
  glDisable(GL_DEPTH_TEST);
  glUseProgram(g.sky.id());
  glUniformMatrix4fv(g.sky.uniform("u_proj"), 1, GL_FALSE, glm::value_ptr(proj));
  glUniformMatrix3fv(g.sky.uniform("u_view_to_world"), 1, GL_FALSE, glm::value_ptr(view_to_world));
  set_sky_uniforms(g.sky, look_);
  glBindVertexArray(g.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  if (container) {
    float faces[36][6];
    box_faces(*container, faces);
    glBindBuffer(GL_ARRAY_BUFFER, g.room_vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof faces, faces);
    const Vec3 size{container->max.x - container->min.x, container->max.y - container->min.y,
                    container->max.z - container->min.z};
    const float tile = std::max({size.x, size.y, size.z}) / 16.0f;
    glUseProgram(g.room.id());
    const glm::mat4 vp = proj * view;
    glUniformMatrix4fv(g.room.uniform("u_view_proj"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform1f(g.room.uniform("u_tile"), tile);
    const glm::vec3 sun = unit(look_.sun_direction);
    glUniform3fv(g.room.uniform("u_sun"), 1, glm::value_ptr(sun));
    glUniform3fv(g.room.uniform("u_tile_light"), 1, look_.tile_light.data());
    glUniform3fv(g.room.uniform("u_tile_dark"), 1, look_.tile_dark.data());
    // The near faces would hide the water: cull the faces that turn towards the camera.
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);
    glBindVertexArray(g.room_vao);
    glDrawArrays(GL_TRIANGLES, 0, 36);
    glDisable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  check_gl("WaterRenderer::draw_background");
}

void WaterRenderer::bind_background() const {
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->scene_fbo);
  glViewport(0, 0, width_, height_);
}

void WaterRenderer::draw_water(const Camera& camera, unsigned point_vao, unsigned point_buffer, std::size_t count,
                               float particle_radius,
                               unsigned target_fbo, WaterView view_kind, SpeedTint tint) {
  gl_->tint = tint;
  gl_->view = view_matrix(camera);
  gl_->proj = projection_matrix(camera, width_, height_);
  glViewport(0, 0, width_, height_);
  if (timer_) timer_->end_pass(0);  // the background, and what the caller drew into it
  if (splat_mode_ == WaterSplatMode::compute)
    splat_spheres(point_buffer, count, particle_radius);
  else
    draw_spheres(point_vao, count, particle_radius);
  smooth_depth(particle_radius);
  if (timer_) timer_->end_pass(3);
  shade(target_fbo, view_kind);
  if (timer_) timer_->end_pass(4);
  if (view_kind == WaterView::shaded) draw_diffuse(target_fbo, particle_radius);
  if (timer_) timer_->end_pass(5);
  glBindVertexArray(0);
  glUseProgram(0);
  check_gl("WaterRenderer::draw_water");
}

// Passes 2 and 3: the thickness (additive, tested against the background's depth, writing
// none), then the nearest sphere's depth (into the background's depth buffer too).
void WaterRenderer::draw_spheres(unsigned point_vao, std::size_t count, float particle_radius) {
  Gl& g = *gl_;
  last_splat_ = WaterSplatMode::sprites;
  const glm::mat4& view = g.view;
  const glm::mat4& proj = g.proj;
  const float radius = particle_radius * look_.sphere_scale;
  const GLsizei n = static_cast<GLsizei>(count);
  glBindVertexArray(point_vao);
  glEnable(GL_PROGRAM_POINT_SIZE);
  auto sprite_uniforms = [&](const GlProgram& p) {
    glUseProgram(p.id());
    glUniformMatrix4fv(p.uniform("u_view"), 1, GL_FALSE, glm::value_ptr(view));
    glUniformMatrix4fv(p.uniform("u_proj"), 1, GL_FALSE, glm::value_ptr(proj));
    glUniform1f(p.uniform("u_radius"), radius);
    glUniform2f(p.uniform("u_viewport"), static_cast<float>(width_), static_cast<float>(height_));
  };
  glBindFramebuffer(GL_FRAMEBUFFER, g.thickness_fbo);
  const float zero[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, zero);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);
  sprite_uniforms(g.thickness);
  glUniform1f(g.thickness.uniform("u_fill_inverse"), fill_inverse(particle_radius, radius));
  if (n > 0) glDrawArrays(GL_POINTS, 0, n);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  if (timer_) timer_->end_pass(1);

  glBindFramebuffer(GL_FRAMEBUFFER, g.depth_fbo);
  const float none[4] = {kNoWater, 0, 0, 0};  // no water, speed 0
  glClearBufferfv(GL_COLOR, 0, none);
  sprite_uniforms(g.depth);
  glUniform1i(g.depth.uniform("u_sprite_at_front"), 1);
  if (n > 0) glDrawArrays(GL_POINTS, 0, n);
  if (timer_) timer_->end_pass(2);
}

// Passes 2 and 3 by the compute splat (render/water_splat.h), into the same targets.
void WaterRenderer::splat_spheres(unsigned point_buffer, std::size_t count, float particle_radius) {
  Gl& g = *gl_;
  if (!splat_) splat_ = std::make_unique<WaterSplat>(width_, height_, g.raw_depth, g.thickness_tex, g.scene_depth);
  last_splat_ = WaterSplatMode::compute;
  const float radius = particle_radius * look_.sphere_scale;
  const float zero[4] = {0, 0, 0, 0}, none[4] = {kNoWater, 0, 0, 0};
  glClearTexImage(g.thickness_tex, 0, GL_RED, GL_FLOAT, zero);
  glClearTexImage(g.raw_depth, 0, GL_RG, GL_FLOAT, none);
  SplatInputs in;
  in.particle_buffer = point_buffer;
  in.count = count;
  in.sphere_radius = radius;
  in.fill_inverse = fill_inverse(particle_radius, radius);
  in.speed = g.tint.on;
  in.view = glm::value_ptr(g.view);
  in.proj = glm::value_ptr(g.proj);
  splat_->splat(in);
  if (timer_) timer_->end_pass(1);
  splat_->resolve(in, kNoWater * 0.5f);
  if (timer_) timer_->end_pass(2);
}

// Pass 4: across into tmp, down into smooth; again from smooth, look().filter_passes times.
void WaterRenderer::smooth_depth(float particle_radius) {
  Gl& g = *gl_;
  const glm::mat4& proj = g.proj;
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(g.empty_vao);
  glUseProgram(g.smooth.id());
  glUniform1f(g.smooth.uniform("u_filter_radius"), look_.filter_radius * particle_radius);
  glUniform1f(g.smooth.uniform("u_depth_range"), look_.depth_range * particle_radius);
  glUniform1f(g.smooth.uniform("u_pixels_per_m"), proj[1][1] * static_cast<float>(height_) * 0.5f);
  glUniform1i(g.smooth.uniform("u_max_radius_px"), look_.max_filter_pixels);
  glUniform1f(g.smooth.uniform("u_no_water"), kNoWater * 0.5f);
  GLuint source = g.raw_depth;
  for (int pass = 0; pass < std::max(look_.filter_passes, 1); ++pass) {
    glBindFramebuffer(GL_FRAMEBUFFER, g.tmp_fbo);
    bind_texture_unit(0, source, g.smooth, "u_depth");
    glUniform2f(g.smooth.uniform("u_step"), 1.0f / static_cast<float>(width_), 0.0f);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindFramebuffer(GL_FRAMEBUFFER, g.smooth_fbo);
    bind_texture_unit(0, g.tmp_depth, g.smooth, "u_depth");
    glUniform2f(g.smooth.uniform("u_step"), 0.0f, 1.0f / static_cast<float>(height_));
    glDrawArrays(GL_TRIANGLES, 0, 3);
    source = g.smooth_depth;
  }
}

// Pass 5, into the caller's framebuffer; the depth it writes is the background's with the
// water's spheres in it, so that what is drawn after (the container's edges) is hidden right.
void WaterRenderer::shade(unsigned target_fbo, WaterView view_kind) {
  Gl& g = *gl_;
  const glm::mat4& view = g.view;
  const glm::mat4& proj = g.proj;
  glBindFramebuffer(GL_FRAMEBUFFER, target_fbo);
  glBindVertexArray(g.empty_vao);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_TRUE);
  const GlProgram& s = g.shade;
  glUseProgram(s.id());
  bind_texture_unit(0, g.scene_colour, s, "u_scene_colour");
  bind_texture_unit(1, g.scene_depth, s, "u_scene_depth");
  bind_texture_unit(2, g.smooth_depth, s, "u_water_depth");
  bind_texture_unit(3, g.thickness_tex, s, "u_thickness");
  bind_texture_unit(4, g.raw_depth, s, "u_raw_depth");
  glUniform1i(s.uniform("u_speed_tint"), g.tint.on ? 1 : 0);
  glUniform1f(s.uniform("u_speed_min"), g.tint.speed_min);
  glUniform1f(s.uniform("u_speed_max"), g.tint.speed_max);
  glUniform3fv(s.uniform("u_stops"), kColourStops, colour_stops()[0].data());
  const glm::mat3 view_to_world = glm::transpose(glm::mat3(view));
  glUniformMatrix4fv(s.uniform("u_proj"), 1, GL_FALSE, glm::value_ptr(proj));
  glUniformMatrix3fv(s.uniform("u_view_to_world"), 1, GL_FALSE, glm::value_ptr(view_to_world));
  glUniform2f(s.uniform("u_texel"), 1.0f / static_cast<float>(width_), 1.0f / static_cast<float>(height_));
  glUniform1f(s.uniform("u_no_water"), kNoWater * 0.5f);
  glUniform3fv(s.uniform("u_sea_colour"), 1, look_.sea_colour.data());
  glUniform3fv(s.uniform("u_absorption"), 1, look_.absorption.data());
  glUniform1f(s.uniform("u_refraction"), look_.refraction);
  glUniform1i(s.uniform("u_debug_view"), static_cast<int>(view_kind));
  set_sky_uniforms(s, look_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthFunc(GL_LESS);
  glActiveTexture(GL_TEXTURE0);
}

void WaterRenderer::set_diffuse(const std::vector<float>& xyz_kind_life) {
  Gl& g = *gl_;
  const std::size_t count = xyz_kind_life.size() / 4;
  ensure_diffuse_capacity(count);
  if (count > 0) {
    glBindBuffer(GL_ARRAY_BUFFER, g.diffuse_vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(count * 4 * sizeof(float)), xyz_kind_life.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }
  g.diffuse_count = count;
  check_gl("WaterRenderer::set_diffuse");
}

bool WaterRenderer::ensure_diffuse_capacity(std::size_t count) {
  Gl& g = *gl_;
  if (count <= g.diffuse_capacity && g.diffuse_capacity > 0) return false;
  g.diffuse_capacity = std::max<std::size_t>({count, 2 * g.diffuse_capacity, 1024});
  glBindBuffer(GL_ARRAY_BUFFER, g.diffuse_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.diffuse_capacity * 4 * sizeof(float)), nullptr,
               GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  check_gl("WaterRenderer::ensure_diffuse_capacity");
  return true;
}

unsigned WaterRenderer::diffuse_buffer() const { return gl_->diffuse_vbo; }

void WaterRenderer::set_diffuse_count(std::size_t count) {
  gl_->diffuse_count = std::min(count, gl_->diffuse_capacity);
}

// Spray and foam over the shaded water: soft white discs of half a particle radius, blended,
// depth-tested (not written) against the water and the background.
void WaterRenderer::draw_diffuse(unsigned target_fbo, float particle_radius) {
  Gl& g = *gl_;
  if (g.diffuse_count == 0) return;
  glBindFramebuffer(GL_FRAMEBUFFER, target_fbo);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  const GlProgram& p = g.diffuse;
  glUseProgram(p.id());
  glUniformMatrix4fv(p.uniform("u_view"), 1, GL_FALSE, glm::value_ptr(g.view));
  glUniformMatrix4fv(p.uniform("u_proj"), 1, GL_FALSE, glm::value_ptr(g.proj));
  glUniform1f(p.uniform("u_radius"), 0.5f * particle_radius);
  glUniform1f(p.uniform("u_viewport_height"), static_cast<float>(height_));
  glUniform1f(p.uniform("u_lift"), 3.0f * particle_radius * look_.sphere_scale);
  glBindVertexArray(g.diffuse_vao);
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(g.diffuse_count));
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

namespace {

void read_red(GLuint fbo, int width, int height, std::vector<float>& out) {
  out.resize(static_cast<std::size_t>(width) * height);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, out.data());
  check_gl("WaterRenderer read-back");
}

}  // namespace

void WaterRenderer::read_depth(bool smoothed, std::vector<float>& depth) const {
  read_red(smoothed ? gl_->smooth_fbo : gl_->depth_fbo, width_, height_, depth);
}

void WaterRenderer::read_thickness(std::vector<float>& thickness) const {
  read_red(gl_->thickness_fbo, width_, height_, thickness);
}

}  // namespace dfpbf::render
