#include "render/mesh_renderer.h"
#include "render/camera_matrices.h"
#include "render/embedded_shaders.h"
#include "render/gl_program.h"
#include "render/lighting.h"
#include "render/mesh_normals.h"
#include "render/render_error.h"

#include <glad/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <iterator>
#include <string>

namespace dfpbf::render {

struct MeshRenderer::Gl {
  GlProgram program{"mesh", shaders::mesh_vert, shaders::mesh_frag};
  GLuint vao = 0, vbo = 0, ibo = 0;  // every mesh in one vertex and one index buffer
};

MeshRenderer::MeshRenderer() : gl_(std::make_unique<Gl>()) {
  Gl& g = *gl_;
  constexpr GLsizei stride = MeshWithNormals::kFloatsPerVertex * sizeof(float);
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(1);
  glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);  // recorded in the vertex array
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (glGetError() != GL_NO_ERROR) throw RenderError("OpenGL error in MeshRenderer set-up");
}

MeshRenderer::~MeshRenderer() {
  if (!gl_) return;
  const GLuint buffers[] = {gl_->vbo, gl_->ibo};
  glDeleteBuffers(static_cast<GLsizei>(std::size(buffers)), buffers);
  glDeleteVertexArrays(1, &gl_->vao);
}

void MeshRenderer::upload(const std::vector<RenderMesh>& meshes) {
  // Every mesh checked and given normals before anything is replaced.
  std::vector<float> vertices;
  std::vector<uint32_t> indices;
  std::vector<Range> ranges;
  std::vector<Rgb> colours;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const MeshWithNormals shaded = with_normals(meshes[m], "mesh " + std::to_string(m));
    const auto base = static_cast<uint32_t>(vertices.size() / MeshWithNormals::kFloatsPerVertex);
    vertices.insert(vertices.end(), shaded.vertices.begin(), shaded.vertices.end());
    ranges.push_back({indices.size(), shaded.triangles.size()});
    for (uint32_t i : shaded.triangles) indices.push_back(base + i);
    colours.push_back(meshes[m].colour);
  }
  glBindVertexArray(gl_->vao);
  glBindBuffer(GL_ARRAY_BUFFER, gl_->vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (glGetError() != GL_NO_ERROR) throw RenderError("OpenGL error in MeshRenderer::upload");
  ranges_ = std::move(ranges);
  colours_ = std::move(colours);
  models_.assign(colours_.size(), kIdentityModelMatrix);
}

void MeshRenderer::set_transforms(const std::vector<ModelMatrix>& models) {
  if (models.size() != colours_.size())
    throw RenderError("set_mesh_transforms: " + std::to_string(models.size()) + " model matrices for " +
                      std::to_string(colours_.size()) + " meshes");
  models_ = models;
}

void MeshRenderer::draw(const Camera& camera, int width, int height) {
  if (colours_.empty()) return;
  const GlProgram& p = gl_->program;
  const glm::mat4 view = view_matrix(camera);
  const glm::mat4 proj = projection_matrix(camera, width, height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  // No face culling: a closed mesh's back faces lose the depth test anyway, and an open one (or
  // one turned inside out) still shows whatever side faces the camera.
  glDisable(GL_CULL_FACE);
  glUseProgram(p.id());
  glUniformMatrix4fv(p.uniform("u_proj"), 1, GL_FALSE, glm::value_ptr(proj));
  glUniform3fv(p.uniform("u_light"), 1, kLightTowardsView.data());
  glBindVertexArray(gl_->vao);
  for (std::size_t m = 0; m < colours_.size(); ++m) {
    if (ranges_[m].count == 0) continue;
    const glm::mat4 model_view = view * glm::make_mat4(models_[m].data());
    glUniformMatrix4fv(p.uniform("u_model_view"), 1, GL_FALSE, glm::value_ptr(model_view));
    glUniform3fv(p.uniform("u_colour"), 1, colours_[m].data());
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(ranges_[m].count), GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(ranges_[m].first * sizeof(uint32_t)));
  }
  glBindVertexArray(0);
  glUseProgram(0);
  if (glGetError() != GL_NO_ERROR) throw RenderError("OpenGL error in MeshRenderer::draw");
}

}  // namespace dfpbf::render
