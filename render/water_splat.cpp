#include "render/water_splat.h"
#include "render/embedded_shaders.h"
#include "render/gl_program.h"
#include "render/render_error.h"

#include <glad/gl.h>

#include <cmath>
#include <iterator>
#include <string>

namespace dfpbf::render {

namespace {

// Fixed-point units of thickness a metre: 2^20, so a micrometre resolves and 4 km of water fit.
constexpr float kThicknessScale = 1048576.0f;
constexpr GLuint kLocalSize = 64;  // water_splat.comp's local_size_x

GLuint make_uint_image(int width, int height) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32UI, width, height);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

}  // namespace

struct WaterSplat::Gl {
  GlProgram splat{"water_splat", with_include(shaders::water_splat_comp, shaders::sphere_bounds_glsl).c_str()};
  GlProgram resolve{"water_resolve", shaders::fullscreen_vert, shaders::water_resolve_frag};
  GLuint depth_bits = 0, thickness_fixed = 0, speed_bits = 0;
  GLuint scene_depth = 0;
  GLuint resolve_fbo = 0, empty_vao = 0;
};

WaterSplat::WaterSplat(int width, int height, unsigned raw_depth, unsigned thickness, unsigned scene_depth)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  Gl& g = *gl_;
  g.depth_bits = make_uint_image(width, height);
  g.thickness_fixed = make_uint_image(width, height);
  g.speed_bits = make_uint_image(width, height);
  g.scene_depth = scene_depth;
  glGenFramebuffers(1, &g.resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.resolve_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, raw_depth, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, thickness, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, scene_depth, 0);
  const GLenum targets[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, targets);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("the water style's splat resolve framebuffer is incomplete");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glGenVertexArrays(1, &g.empty_vao);
  check_gl("WaterSplat set-up");
}

WaterSplat::~WaterSplat() {
  const Gl& g = *gl_;
  const GLuint textures[] = {g.depth_bits, g.thickness_fixed, g.speed_bits};
  glDeleteTextures(static_cast<GLsizei>(std::size(textures)), textures);
  glDeleteFramebuffers(1, &g.resolve_fbo);
  glDeleteVertexArrays(1, &g.empty_vao);
}

namespace {

// One pass of water_splat.comp over `count` particles, in dispatches of at most the 65535
// groups that GL guarantees (4.2M particles).
void dispatch(const GlProgram& p, std::size_t count, int pass) {
  constexpr std::size_t kMostGroups = 65535;
  glUniform1i(p.uniform("u_pass"), pass);
  for (std::size_t first = 0; first < count; first += kMostGroups * kLocalSize) {
    const std::size_t left = (count - first + kLocalSize - 1) / kLocalSize;
    glUniform1ui(p.uniform("u_first"), static_cast<GLuint>(first));
    glDispatchCompute(static_cast<GLuint>(left < kMostGroups ? left : kMostGroups), 1, 1);
  }
}

}  // namespace

void WaterSplat::splat(const SplatInputs& in) {
  Gl& g = *gl_;
  // No water: the largest positive float's bits win no minimum; no thickness; speed 0.
  const GLuint far_bits = 0x7f7fffffu, zero = 0u;
  glClearTexImage(g.depth_bits, 0, GL_RED_INTEGER, GL_UNSIGNED_INT, &far_bits);
  glClearTexImage(g.thickness_fixed, 0, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  if (in.speed) glClearTexImage(g.speed_bits, 0, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  if (in.count == 0) return;
  const GlProgram& p = g.splat;
  glUseProgram(p.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, in.particle_buffer);
  glBindImageTexture(0, g.depth_bits, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
  glBindImageTexture(1, g.thickness_fixed, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
  glBindImageTexture(2, g.speed_bits, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.scene_depth);
  glUniform1i(p.uniform("u_scene_depth"), 0);
  glUniformMatrix4fv(p.uniform("u_view"), 1, GL_FALSE, in.view);
  glUniformMatrix4fv(p.uniform("u_proj"), 1, GL_FALSE, in.proj);
  glUniform1f(p.uniform("u_radius"), in.sphere_radius);
  glUniform2f(p.uniform("u_viewport"), static_cast<float>(width_), static_cast<float>(height_));
  glUniform1ui(p.uniform("u_count"), static_cast<GLuint>(in.count));
  glUniform1f(p.uniform("u_fill_inverse"), in.fill_inverse);
  glUniform1f(p.uniform("u_thickness_scale"), kThicknessScale);
  // The framebuffer writes of the background (its depth) before the splat reads them.
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                  GL_SHADER_STORAGE_BARRIER_BIT);
  dispatch(p, in.count, 0);
  if (in.speed) {
    // The second pass compares with the finished minimum.
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    dispatch(p, in.count, 1);
  }
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
  glUseProgram(0);
  check_gl("WaterSplat::splat");
}

void WaterSplat::resolve(const SplatInputs& in, float no_water) {
  Gl& g = *gl_;
  // The images' writes before the resolve fetches them as textures (and before the next
  // frame's clears).
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT);
  glBindFramebuffer(GL_FRAMEBUFFER, g.resolve_fbo);
  glViewport(0, 0, width_, height_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  const GlProgram& p = g.resolve;
  glUseProgram(p.id());
  bind_texture_unit(0, g.depth_bits, p, "u_depth_bits");
  bind_texture_unit(1, g.thickness_fixed, p, "u_thickness_fixed");
  bind_texture_unit(2, g.speed_bits, p, "u_speed_bits");
  glUniformMatrix4fv(p.uniform("u_proj"), 1, GL_FALSE, in.proj);
  glUniform1f(p.uniform("u_no_water"), no_water);
  glUniform1f(p.uniform("u_thickness_scale"), kThicknessScale);
  glUniform1i(p.uniform("u_speed_on"), in.speed ? 1 : 0);
  glBindVertexArray(g.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  glActiveTexture(GL_TEXTURE0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("WaterSplat::resolve");
}

}  // namespace dfpbf::render
