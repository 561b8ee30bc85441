// Draws the rigid bodies' meshes: static triangle meshes uploaded once, each placed by its own
// model matrix, lit like the particle sprites (render/lighting.h) in each mesh's colour. Draws
// into whatever framebuffer is bound (the point renderer's multisampled one), depth-tested and
// depth-writing, so that meshes and sprites hide each other where they should whichever is
// drawn first. Needs the GL context current; no GL types in this header.
#pragma once

#include "render/camera.h"
#include "render/render_mesh.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace dfpbf::render {

class MeshRenderer {
 public:
  MeshRenderer();  // throws RenderError
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  // Replaces the meshes (empty: none), with normals from with_normals() (render/mesh_normals.h),
  // and sets every model matrix to the identity. Throws RenderError, keeping the meshes drawn
  // until then, when a mesh's indices are bad.
  void upload(const std::vector<RenderMesh>& meshes);
  std::size_t mesh_count() const { return colours_.size(); }
  // One a mesh, in upload()'s order; throws RenderError when the count differs.
  void set_transforms(const std::vector<ModelMatrix>& models);

  // The meshes as `camera` sees them in a width x height frame, into the bound framebuffer.
  void draw(const Camera& camera, int width, int height);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  std::vector<Rgb> colours_;
  std::vector<ModelMatrix> models_;
  // Each mesh's part of the index buffer.
  struct Range {
    std::size_t first = 0, count = 0;
  };
  std::vector<Range> ranges_;
};

}  // namespace dfpbf::render
