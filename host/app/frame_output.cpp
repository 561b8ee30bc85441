#include "app/frame_output.h"

#if defined(DFPBF_HAVE_RENDER)

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/diffuse_params.h"
#include "engine/point_conversion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace dfpbf::app {

namespace {

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

FrameOutput::FrameOutput(const FrameSettings& settings, const Scene& scene, const InitialState& initial) {
  renderer_ = std::make_unique<render::FrameRenderer>(settings.width, settings.height, settings.cuda_device);
  try_sharing_ = settings.cuda_device >= 0;
  const RenderSettings& look = scene.render;
  fps_ = settings.fps > 0 ? settings.fps : look.fps;
  style_ = settings.style.empty() ? look.style : settings.style;
  renderer_->set_style(style_ == "water" ? render::RenderStyle::water : render::RenderStyle::particles);
  diffuse_ = wants_diffuse_particles(scene, style_);
  speed_tint_ = style_ == "water" && look.water_speed_tint;
  renderer_->set_water_speed_tint(speed_tint_);
  renderer_->set_water_splat(look.water_splat == "sprites" ? render::WaterSplatMode::sprites
                                                            : render::WaterSplatMode::compute);
  diffuse_params_ = make_diffuse_params(scene, 0.0, 0);
  box_.min = to_vec3(scene.container.min);
  box_.max = to_vec3(scene.container.max);
  radius_ = static_cast<float>(scene.particle_radius);
  if (look.camera) {
    const RenderCamera& c = *look.camera;
    renderer_->set_camera(render::camera_looking_at(to_vec3(c.position), to_vec3(c.look_at), to_vec3(c.up),
                                                    static_cast<float>(c.fov_deg), box_));
  }
  // Automatic top of the colour map: the speed of a fall through the container's height.
  const double g = std::sqrt(scene.gravity.x * scene.gravity.x + scene.gravity.y * scene.gravity.y +
                             scene.gravity.z * scene.gravity.z);
  const double height = scene.container.max.z - scene.container.min.z;
  const double automatic = std::sqrt(2.0 * std::max(g, 1e-3) * std::max(height, 1e-3));
  speed_min_ = static_cast<float>(look.speed_min);
  speed_max_ = static_cast<float>(settings.speed_max > 0 ? settings.speed_max : look.speed_max.value_or(automatic));
  if (!(speed_max_ > speed_min_)) speed_max_ = speed_min_ + 1e-3f;  // --speed-max below render.speed_min
  renderer_->set_speed_min(speed_min_);
  // Smaller, so that the fluid shows between them.
  if (look.show_boundary) renderer_->set_body_particles(to_vec3s(initial.boundary_positions), radius_ * 0.5f);
  // The rigid bodies as shaded meshes, in world coordinates at t = 0; set_body_poses moves them.
  std::vector<render::RenderMesh> meshes;
  for (const BodySample& b : initial.bodies) {
    render::RenderMesh m;
    m.vertices = to_vec3s(b.mesh.vertices);
    for (const auto& t : b.mesh.triangles) m.triangles.insert(m.triangles.end(), t.begin(), t.end());
    m.colour = b.dynamic ? render::Rgb{0.95f, 0.45f, 0.1f} : render::Rgb{0.85f, 0.85f, 0.8f};
    meshes.push_back(std::move(m));
  }
  if (!meshes.empty()) renderer_->set_meshes(std::move(meshes));
}

// Model matrix of body k: x = R (x0 - c0) + c, column-major.
void FrameOutput::set_body_poses(const RigidBodies& bodies) {
  std::vector<render::ModelMatrix> m(bodies.count());
  for (std::size_t k = 0; k < bodies.count(); ++k) {
    const glm::dmat3 r = glm::mat3_cast(bodies.state(k).orientation);
    const glm::dvec3 t = bodies.state(k).centre - r * bodies.sample(k).centre;
    render::ModelMatrix& a = m[k];
    for (int col = 0; col < 3; ++col) {
      for (int row = 0; row < 3; ++row) a[4 * col + row] = static_cast<float>(r[col][row]);
      a[4 * col + 3] = 0.0f;
    }
    for (int row = 0; row < 3; ++row) a[12 + row] = static_cast<float>(t[row]);
    a[15] = 1.0f;
  }
  if (!m.empty()) renderer_->set_mesh_transforms(m);
}

FrameOutput::~FrameOutput() {
  try {
    finish();
  } catch (...) {
  }
}

std::string FrameOutput::sharing_note() const {
  if (!try_sharing_) return "uploaded from the host (CPU backend)";
  return "CUDA-GL sharing " + renderer_->cuda_sharing_note();
}

void FrameOutput::open(const std::string& frames_dir) {
  dir_ = frames_dir;
  std::filesystem::create_directories(dir_);
  const int workers = render::PngQueue::default_workers();
  queue_ = std::make_unique<render::PngQueue>(static_cast<std::size_t>(workers + 2), workers);
}

void FrameOutput::advance_diffuse(Backend& b, double dt, long step) {
  if (!diffuse_) return;
  DiffuseParams p = diffuse_params_;
  p.dt = static_cast<float>(dt);
  p.step = static_cast<uint32_t>(step);
  b.update_diffuse(p);
}

// The diffuse particles into the renderer's buffer: written there by the backend through CUDA-GL
// sharing where it can, else downloaded, packed and uploaded.
void FrameOutput::fill_diffuse(Backend& b) {
  const float lifetime = diffuse_params_.lifetime;
  if (try_sharing_ && !diffuse_uploaded_) {
    const std::size_t cap = diffuse_params_.capacity;
    long count = -1;
    auto write = [&](void* p) { return count = b.write_diffuse_attributes(p, cap, lifetime); };
    if (renderer_->write_diffuse_from_cuda(cap, write)) {
      diffuse_most_ = std::max(diffuse_most_, count);
      return;
    }
    diffuse_uploaded_ = true;  // declined or unavailable: upload from now on
  }
  b.download_diffuse(diffuse_particles_);
  diffuse_most_ = std::max(diffuse_most_, static_cast<long>(diffuse_particles_.size()));
  diffuse_packed_.resize(4 * diffuse_particles_.size());
  for (std::size_t k = 0; k < diffuse_particles_.size(); ++k) {
    const DiffuseParticle& d = diffuse_particles_[k];
    float* q = diffuse_packed_.data() + 4 * k;
    q[0] = d.x.x;
    q[1] = d.x.y;
    q[2] = d.x.z;
    q[3] = diffuse_kind_and_life(d, lifetime);
  }
  renderer_->set_diffuse_particles(diffuse_packed_);
}

void FrameOutput::fill_buffer(Backend& b) {
  if (diffuse_) fill_diffuse(b);
  const std::size_t n = b.fluid_count();
  if (try_sharing_) {
    shared_ = renderer_->write_particles_from_cuda(n, [&](void* p) { return b.write_render_attributes(p, n); });
    if (shared_) return;
    try_sharing_ = false;  // it said why (sharing_note); upload from now on
  }
  shared_ = false;
  b.download(x_, v_, id_);
  speed_.resize(v_.size());
  for (std::size_t i = 0; i < v_.size(); ++i) speed_[i] = length(v_[i]);
  renderer_->upload_particles(x_, speed_);
}

void FrameOutput::catch_up(Backend& b, double t, long step) {
  if (static_cast<double>(next_) > t * fps_ + 1e-6) return;
  Pending p;
  p.first_row = timings_.size();
  while (static_cast<double>(next_) <= t * fps_ + 1e-6) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05ld.png", next_);
    p.names.push_back(dir_ + "/" + name);
    FrameTiming row;
    row.frame = next_;
    row.time = t;
    row.step = step;
    row.drawn = p.names.size() == 1;
    timings_.push_back(row);
    ++next_;
  }
  FrameTiming& row = timings_[p.first_row];
  row.sim_ms = sim_ms_since_frame_;
  sim_ms_since_frame_ = 0.0;

  const auto t0 = clock::now();
  fill_buffer(b);
  const auto t1 = clock::now();
  renderer_->set_time(held_time_ >= 0.0 ? held_time_ : t);
  renderer_->draw_buffered(b.fluid_count(), box_, radius_, speed_max_);
  const auto t2 = clock::now();
  if (!renderer_->start_read_back()) {  // both buffers busy: cannot happen, collect_one() keeps one free
    collect_one();
    renderer_->start_read_back();
  }
  const auto t3 = clock::now();
  row.attributes_ms = ms_between(t0, t1);
  row.render_ms = ms_between(t1, t2);  // the draw's submission; the GPU time replaces it at collection
  row.readback_ms = ms_between(t2, t3);
  p.drawn_at = t1;
  pending_.push_back(std::move(p));
  // Two in rotation: collect the previous frame now that this one is on its way.
  while (renderer_->pending_read_backs() >= render::FrameRenderer::kReadBackSlots) collect_one();
}

void FrameOutput::collect_one() {
  if (pending_.empty()) return;
  const auto t0 = clock::now();
  auto rgba = std::make_shared<std::vector<uint8_t>>();
  double gpu_ms = std::nan("");
  if (!renderer_->collect_read_back(*rgba, &gpu_ms)) return;
  Pending p = std::move(pending_.front());
  pending_.pop_front();
  FrameTiming& row = timings_[p.first_row];
  const auto t1 = clock::now();
  row.readback_ms += ms_between(t0, t1);
  // The GPU's own time of the draw, where the driver's timer query gives a believable one (Mesa's
  // llvmpipe has been seen to give a first result of hours): no longer than draw to collection.
  if (std::isfinite(gpu_ms) && gpu_ms >= 0.0 && gpu_ms <= ms_between(p.drawn_at, t1)) row.render_ms = gpu_ms;
  for (std::size_t i = 0; i < p.names.size(); ++i)
    queue_->push(std::move(p.names[i]), rgba, renderer_->width(), renderer_->height(), true,
                 static_cast<long>(p.first_row + i));
}

void FrameOutput::finish() {
  if (!queue_ || finished_) return;
  while (!pending_.empty()) collect_one();
  finished_ = true;
  queue_->finish();
  written_ = queue_->written();
  for (const render::PngQueue::EncodeTime& e : queue_->encode_times())
    if (e.tag >= 0 && static_cast<std::size_t>(e.tag) < timings_.size()) timings_[e.tag].encode_ms = e.ms;
}

}  // namespace dfpbf::app

#endif  // DFPBF_HAVE_RENDER
