// The frame path of `dfpbf run` and `dfpbf bench --render`: the scene's look (camera, colour
// range, boundary particles) on a FrameRenderer, frames at a fixed rate in simulated time,
// pixel-buffer read-back, PNGs on worker threads, and the time each frame cost.
//
// Frame k shows t = k / fps and is rendered after the step that reaches it (a step that passes
// several frame times renders its state once and writes it for each). Particles reach the GL
// buffer through CUDA-GL sharing where the backend is CUDA and the GL context is on that GPU,
// else through download() and an upload. The draw is read back through two pixel-buffer
// objects in rotation (a frame is collected while the next is drawn), and the PNGs are
// encoded on worker threads (render::PngQueue). finish() collects and writes every frame
// started, also after Ctrl-C or a failed step.
#pragma once

#if defined(DFPBF_HAVE_RENDER)

#include "engine/backend.h"
#include "engine/rigid_bodies.h"
#include "io/frame_timings.h"
#include "render/frame_renderer.h"
#include "render/png_queue.h"
#include "scene/sampling.h"
#include "scene/scene.h"

#include <chrono>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace dfpbf::app {

struct FrameSettings {
  int width = 1280;
  int height = 720;
  double fps = -1.0;        // < 0: the scene's render.fps
  double speed_max = -1.0;  // < 0: the scene's render.speed_max, else automatic
  int cuda_device = -1;     // the CUDA backend's device (>= 0): render there and share buffers
  std::string style;        // "particles" or "water"; empty: the scene's render.style
};

class FrameOutput {
 public:
  // Starts the renderer (throws render::RenderError saying what is missing).
  FrameOutput(const FrameSettings& settings, const Scene& scene, const InitialState& initial);
  ~FrameOutput();  // finish(), errors dropped

  std::string renderer_description() const { return renderer_->description(); }
  std::string device_note() const { return renderer_->device_note(); }
  // How particles reach the vertex buffer; complete after the first frame.
  std::string sharing_note() const;
  float speed_min() const { return speed_min_; }
  float speed_max() const { return speed_max_; }
  double fps() const { return fps_; }
  const std::string& style() const { return style_; }
  bool speed_tint() const { return speed_tint_; }  // the water style coloured by speed

  // Creates DIR (the frames folder); call once the output folder exists.
  void open(const std::string& frames_dir);
  // The wall time of a step, counted towards the next frame drawn.
  void add_simulation_ms(double ms) { sim_ms_since_frame_ += ms; }
  // The overlay shows t_s on every frame instead of each frame's own time (bench frames, which
  // all show one state); a negative value undoes it.
  void hold_overlay_time(double t_s) { held_time_ = t_s; }
  // Where the rigid bodies' meshes are drawn from now on (their current poses).
  void set_body_poses(const RigidBodies& bodies);
  // The water style's spray, foam and bubbles: one step of them after each finished step (the
  // backend computes them; engine/diffuse_params.h), where the scene's frames have them.
  void advance_diffuse(Backend& b, double dt, long step);
  bool has_diffuse() const { return diffuse_; }
  long diffuse_most() const { return diffuse_most_; }  // at once, in the frames so far
  long diffuse_cap() const { return diffuse_params_.capacity; }
  // Renders every frame whose time is at or before t (the backend's state after step `step`).
  void catch_up(Backend& b, double t, long step);
  // Collects every frame still in the read-back buffers and writes every queued PNG.
  void finish();

  long frames() const { return next_; }
  long written() const { return written_; }
  // One row a frame; encode times are filled in by finish().
  const std::vector<FrameTiming>& timings() const { return timings_; }

 private:
  using clock = std::chrono::steady_clock;
  struct Pending {
    std::vector<std::string> names;  // the frames this image stands for
    std::size_t first_row;           // its first row in timings_
    clock::time_point drawn_at;      // when its draw began
  };
  void fill_buffer(Backend& b);
  void fill_diffuse(Backend& b);
  void collect_one();

  std::unique_ptr<render::FrameRenderer> renderer_;
  std::unique_ptr<render::PngQueue> queue_;
  std::deque<Pending> pending_;
  std::vector<FrameTiming> timings_;
  render::RenderBox box_;
  float radius_ = 0.0f, speed_min_ = 0.0f, speed_max_ = 1.0f;
  double fps_ = 30.0;
  std::string style_;
  bool diffuse_ = false;  // the frames carry spray, foam and bubbles
  bool speed_tint_ = false;
  DiffuseParams diffuse_params_{};  // the scene's; dt and step set each step
  std::vector<DiffuseParticle> diffuse_particles_;
  std::vector<float> diffuse_packed_;
  long diffuse_most_ = 0;
  bool diffuse_uploaded_ = false;  // the diffuse particles go through the host (no sharing)
  bool try_sharing_ = false;
  bool shared_ = false;  // the last frame's particles came through CUDA-GL sharing
  std::vector<Vec3> x_, v_;
  std::vector<uint32_t> id_;
  std::vector<float> speed_;
  std::string dir_;
  long next_ = 0, written_ = 0;
  double sim_ms_since_frame_ = 0.0;
  double held_time_ = -1.0;
  bool finished_ = false;
};

}  // namespace dfpbf::app

#endif  // DFPBF_HAVE_RENDER
