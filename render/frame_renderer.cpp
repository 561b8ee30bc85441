#include "render/frame_renderer.h"
#include "render/egl_context.h"
#include "render/overlay.h"
#include "render/png_writer.h"
#include "render/point_renderer.h"

#include <cstring>

namespace dfpbf::render {

struct FrameRenderer::Impl {
  EglContext context;  // first: the point renderer needs it current, and goes before it
  PointRenderer points;
  Impl(int w, int h) : context(), points(w, h) {}
};

FrameRenderer::FrameRenderer(int width, int height)
    : impl_(std::make_unique<Impl>(width, height)), width_(width), height_(height) {}

FrameRenderer::~FrameRenderer() = default;

std::string FrameRenderer::renderer_name() const { return impl_->context.renderer(); }

std::string FrameRenderer::description() const {
  return impl_->context.renderer() + " (OpenGL " + impl_->context.version() + ", " + impl_->context.platform() +
         ", " + std::to_string(impl_->points.samples()) + "x MSAA)";
}

Camera FrameRenderer::camera_for(const RenderBox& container) const {
  return camera_ ? *camera_ : default_camera(container, static_cast<float>(width_) / static_cast<float>(height_));
}

void FrameRenderer::render(const std::vector<Float3>& positions, const std::vector<float>& speed,
                           const RenderBox& container, float particle_radius, float speed_max) {
  draw(positions, speed, container, particle_radius, speed_max);
  impl_->points.read_pixels(bottom_up_);
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  top_down_.resize(bottom_up_.size());
  for (int y = 0; y < height_; ++y)
    std::memcpy(top_down_.data() + row * y, bottom_up_.data() + row * (height_ - 1 - y), row);
}

void FrameRenderer::draw(const std::vector<Float3>& positions, const std::vector<float>& speed,
                         const RenderBox& container, float particle_radius, float speed_max) {
  impl_->context.make_current();
  impl_->points.draw(camera_for(container), positions, speed, draw_container_ ? &container : nullptr,
                     particle_radius, speed_max);
  if (overlay_) impl_->points.draw_overlay(overlay_triangles(width_, height_, speed_max, time_s_));
}

static_assert(FrameRenderer::kReadBackSlots == PointRenderer::kReadBackSlots);

bool FrameRenderer::start_read_back() {
  impl_->context.make_current();
  return impl_->points.start_read_back();
}

bool FrameRenderer::collect_read_back(std::vector<uint8_t>& rgba_bottom_up) {
  impl_->context.make_current();
  return impl_->points.collect_read_back(rgba_bottom_up);
}

int FrameRenderer::pending_read_backs() const { return impl_->points.pending_read_backs(); }

void FrameRenderer::write_png(const std::string& path) const {
  if (top_down_.empty()) throw RenderError("write_png: no frame rendered yet");
  write_png_rgba(path, width_, height_, top_down_, false);
}

}  // namespace dfpbf::render
