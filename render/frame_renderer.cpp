#include "render/frame_renderer.h"
#include "render/egl_context.h"
#include "render/mesh_renderer.h"
#include "render/overlay.h"
#include "render/png_writer.h"
#include "render/point_renderer.h"

#if defined(DFPBF_RENDER_CUDA_SHARING)
#include "render/cuda_gl_buffer.h"
#endif

#include <cmath>
#include <cstring>

namespace dfpbf::render {

struct FrameRenderer::Impl {
  EglContext context;  // first: made before the renderers, which need it current, and gone after them
  PointRenderer points;
  MeshRenderer meshes;
#if defined(DFPBF_RENDER_CUDA_SHARING)
  std::unique_ptr<CudaGlBuffer> shared;          // the particle buffer registered with CUDA
  std::unique_ptr<CudaGlBuffer> shared_diffuse;  // the diffuse particles' buffer
#endif
  bool sharing_failed = false;
  std::string sharing_note;
  Impl(int w, int h, int cuda_device) : context(cuda_device), points(w, h) {
#if defined(DFPBF_RENDER_CUDA_SHARING)
    sharing_note = "not tried yet (the first frame of a CUDA run tries it)";
#else
    sharing_note = "not built (no CUDA in this build): particles are uploaded from the host";
#endif
  }
  ~Impl() {
#if defined(DFPBF_RENDER_CUDA_SHARING)
    context.make_current();
    shared.reset();  // unregistered while the buffer and the context still exist
    shared_diffuse.reset();
#endif
  }
};

FrameRenderer::FrameRenderer(int width, int height, int cuda_device)
    : impl_(std::make_unique<Impl>(width, height, cuda_device)), width_(width), height_(height) {}

FrameRenderer::~FrameRenderer() = default;

std::string FrameRenderer::renderer_name() const { return impl_->context.renderer(); }

std::string FrameRenderer::description() const {
  return impl_->context.renderer() + " (OpenGL " + impl_->context.version() + ", " + impl_->context.platform() +
         ", " + std::to_string(impl_->points.samples()) + "x MSAA)";
}

std::string FrameRenderer::device_note() const { return impl_->context.device_note(); }

bool FrameRenderer::on_cuda_device() const { return impl_->context.on_cuda_device(); }

std::string FrameRenderer::cuda_sharing_note() const { return impl_->sharing_note; }

Camera FrameRenderer::camera_for(const RenderBox& container) const {
  return camera_ ? *camera_ : default_camera(container, static_cast<float>(width_) / static_cast<float>(height_));
}

void FrameRenderer::set_body_particles(const std::vector<Vec3>& positions, float radius, Rgb colour) {
  impl_->context.make_current();
  impl_->points.upload_bodies(positions);
  body_radius_ = radius;
  body_colour_ = colour;
}

void FrameRenderer::set_meshes(std::vector<RenderMesh> meshes) {
  impl_->context.make_current();
  impl_->meshes.upload(meshes);
}

void FrameRenderer::set_mesh_transforms(const std::vector<ModelMatrix>& models) {
  impl_->meshes.set_transforms(models);
}

void FrameRenderer::upload_particles(const std::vector<Vec3>& positions, const std::vector<float>& speed) {
  if (positions.size() != speed.size())
    throw RenderError("render: " + std::to_string(positions.size()) + " positions but " +
                      std::to_string(speed.size()) + " speeds");
  PointRenderer::pack(positions, speed.data(), packed_);
  impl_->context.make_current();
#if defined(DFPBF_RENDER_CUDA_SHARING)
  // A reallocation would leave a CUDA registration pointing at the old storage.
  if (positions.size() > impl_->points.particle_capacity()) impl_->shared.reset();
#endif
  impl_->points.upload_particles(packed_.data(), positions.size());
}

bool FrameRenderer::write_particles_from_cuda(std::size_t count,
                                              const std::function<bool(void* device_float4)>& write) {
#if defined(DFPBF_RENDER_CUDA_SHARING)
  Impl& m = *impl_;
  if (m.sharing_failed) return false;
  m.context.make_current();
  if (count > m.points.particle_capacity()) {
    m.shared.reset();  // unregister before the storage is replaced
    m.points.ensure_particle_capacity(count);
  }
  if (count == 0) return true;
  if (!m.shared) {
    try {
      m.shared = std::make_unique<CudaGlBuffer>(m.points.particle_buffer());
    } catch (const RenderError& e) {
      m.sharing_failed = true;
      m.sharing_note = std::string("unavailable, particles are uploaded from the host: ") + e.what();
      return false;
    }
  }
  const std::size_t need = count * PointRenderer::kFloatsPerParticle * sizeof(float);
  const bool wrote = m.shared->write([&](void* p, std::size_t bytes) {
    if (bytes < need)
      throw RenderError("CUDA-GL sharing: the mapped buffer has " + std::to_string(bytes) + " bytes, " +
                        std::to_string(need) + " needed");
    return write(p);
  });
  if (wrote) m.sharing_note = "on: CUDA writes the vertex buffer (cudaGraphicsGLRegisterBuffer), no copy through the host";
  else m.sharing_note = "declined by the engine (its backend has no device state): particles are uploaded";
  return wrote;
#else
  (void)count;
  (void)write;
  return false;
#endif
}

bool FrameRenderer::write_diffuse_from_cuda(std::size_t capacity,
                                            const std::function<long(void* device_float4)>& write) {
#if defined(DFPBF_RENDER_CUDA_SHARING)
  Impl& m = *impl_;
  if (m.sharing_failed) return false;
  m.context.make_current();
  WaterRenderer& water = m.points.water_renderer();
  if (water.ensure_diffuse_capacity(capacity)) m.shared_diffuse.reset();  // storage replaced: register again
  if (!m.shared_diffuse) {
    try {
      m.shared_diffuse = std::make_unique<CudaGlBuffer>(water.diffuse_buffer());
    } catch (const RenderError&) {
      return false;  // the particles' registration says why, where it fails too
    }
  }
  long count = -1;
  m.shared_diffuse->write([&](void* p, std::size_t bytes) {
    if (bytes < capacity * 4 * sizeof(float))
      throw RenderError("CUDA-GL sharing: the mapped diffuse buffer has " + std::to_string(bytes) + " bytes");
    count = write(p);
    return count >= 0;
  });
  if (count < 0) return false;
  water.set_diffuse_count(static_cast<std::size_t>(count));
  return true;
#else
  (void)capacity;
  (void)write;
  return false;
#endif
}

void FrameRenderer::render(const std::vector<Vec3>& positions, const std::vector<float>& speed,
                           const RenderBox& container, float particle_radius, float speed_max) {
  draw(positions, speed, container, particle_radius, speed_max);
  read_back_now();
}

void FrameRenderer::render_buffered(std::size_t count, const RenderBox& container, float particle_radius,
                                    float speed_max) {
  draw_buffered(count, container, particle_radius, speed_max);
  read_back_now();
}

void FrameRenderer::read_back_now() {
  last_draw_gpu_ms_ = impl_->points.last_draw_gpu_ms();
  impl_->points.read_pixels(bottom_up_);
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  top_down_.resize(bottom_up_.size());
  for (int y = 0; y < height_; ++y)
    std::memcpy(top_down_.data() + row * y, bottom_up_.data() + row * (height_ - 1 - y), row);
}

void FrameRenderer::draw(const std::vector<Vec3>& positions, const std::vector<float>& speed,
                         const RenderBox& container, float particle_radius, float speed_max) {
  upload_particles(positions, speed);
  draw_buffered(positions.size(), container, particle_radius, speed_max);
}

void FrameRenderer::draw_buffered(std::size_t count, const RenderBox& container, float particle_radius,
                                  float speed_max) {
  impl_->context.make_current();
  ParticleStyle style;
  style.radius = particle_radius;
  style.speed_min = speed_min_;
  style.speed_max = speed_max;
  style.body_radius = body_radius_;
  style.body_colour = body_colour_;
  style.water = style_ == RenderStyle::water;
  style.water_view = water_view_;
  style.room = container;
  style.water_speed_tint = water_speed_tint_;
  style.water_splat = water_splat_;
  const Camera camera = camera_for(container);
  impl_->points.draw(camera, count, draw_container_ ? &container : nullptr, style,
                     [&] { impl_->meshes.draw(camera, width_, height_); });
  if (overlay_)
    impl_->points.draw_overlay(
        overlay_triangles(width_, height_, speed_min_, speed_max, time_s_,
                          style_ == RenderStyle::particles || water_speed_tint_, style_ == RenderStyle::water));
  impl_->points.end_frame();
}

void FrameRenderer::set_diffuse_particles(const std::vector<float>& xyz_kind_life) {
  impl_->context.make_current();
  impl_->points.set_diffuse(xyz_kind_life);
}

bool FrameRenderer::read_water_layers(std::vector<float>* raw_depth, std::vector<float>* smoothed_depth,
                                      std::vector<float>* thickness) {
  impl_->context.make_current();
  const WaterRenderer* water = impl_->points.water();
  if (!water) return false;
  if (raw_depth) water->read_depth(false, *raw_depth);
  if (smoothed_depth) water->read_depth(true, *smoothed_depth);
  if (thickness) water->read_thickness(*thickness);
  return true;
}

std::string FrameRenderer::water_splat_used() const {
  const WaterRenderer* water = impl_->points.water();
  if (!water) return "";
  return water->last_splat() == WaterSplatMode::compute ? "compute" : "sprites";
}

static_assert(FrameRenderer::kReadBackSlots == PointRenderer::kReadBackSlots);

bool FrameRenderer::start_read_back() {
  impl_->context.make_current();
  return impl_->points.start_read_back();
}

bool FrameRenderer::collect_read_back(std::vector<uint8_t>& rgba_bottom_up, double* gpu_draw_ms) {
  impl_->context.make_current();
  return impl_->points.collect_read_back(rgba_bottom_up, gpu_draw_ms);
}

int FrameRenderer::pending_read_backs() const { return impl_->points.pending_read_backs(); }

void FrameRenderer::write_png(const std::string& path) const {
  if (top_down_.empty()) throw RenderError("write_png: no frame rendered yet");
  write_png_rgba(path, width_, height_, top_down_, false);
}

}  // namespace dfpbf::render
