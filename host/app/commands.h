// The subcommands of the dfpbf program. Each returns the process exit code.
#pragma once

#include "engine/simulation.h"
#include "scene/sampling.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"

#include <memory>
#include <string>
#include <vector>

namespace dfpbf::app {

// Options every scene-running command shares.
struct SceneOptions {
  std::string scene_path;
  std::string backend = "auto";
  std::string method;            // empty: the scene's
  long steps = -1;               // < 0: the scene's
  double duration = -1.0;        // < 0: the scene's
  std::vector<std::string> sets; // --set key=value
};

// Loads the scene with every command-line override applied (throws SceneError).
Scene load_scene_with_options(const SceneOptions& o);

// A scene loaded, sampled and handed to the backend asked for: what every command starts from.
struct PreparedRun {
  Scene scene;
  InitialState initial;
  std::string backend_name;
  std::string backend_note;
  uint32_t boundary_count = 0;
  int cuda_device = -1;  // the CUDA backend's device, -1 on the CPU
  std::vector<std::string> sampling_notes;  // a line a fluid block: its particles and volume
  std::unique_ptr<Simulation> sim;
};
PreparedRun prepare_run(const SceneOptions& o);

struct RunOptions {
  SceneOptions scene;
  std::string out_dir;           // empty: out/<scene name>
  int vtk_every = -1;            // < 0: the scene's output.vtk_every
  bool quiet = false;
  // Frames (DIR/frames/frame_NNNNN.png), where the build has the renderer.
  bool frames = true;            // --no-frames: false
  double fps = -1.0;             // frames per simulated second; frame k at t = k / fps; < 0: render.fps
  int width = 1280;
  int height = 720;
  double speed_max = -1.0;       // top of the colour map in m/s; < 0: render.speed_max, else sqrt(2 |g| H)
  std::string style;             // "particles" or "water"; empty: render.style
};

struct CompareOptions {
  SceneOptions scene;
  double tolerance_radii = 0.05; // largest position difference allowed, in particle radii
};

struct BenchOptions {
  SceneOptions scene;
  int warmup = 5;
  std::string csv_path;          // empty: out/bench/<scene name>-<backend>.csv
  // --render: after the timed steps, `frames` frames of the last state through the whole frame
  // path (particles to GL, draw, read-back, PNG on the workers) into frames_dir.
  bool render = false;
  bool render_only = false;      // no steps at all: the initial state
  std::string style;             // the frames' style; empty: render.style
  int frames = 30;
  int width = 1920;
  int height = 1080;
  std::string frames_dir;        // empty: out/bench/<scene name>-frames
};

int run_command(const RunOptions& o);
int compare_command(const CompareOptions& o);
int bench_command(const BenchOptions& o);
int info_command();

// Exit codes.
constexpr int kExitOk = 0;
constexpr int kExitMismatch = 1;     // compare: difference past the tolerance
constexpr int kExitBadInput = 2;     // scene file, option or backend
constexpr int kExitSimulation = 3;   // NaN or escaped particle during the run
constexpr int kExitInterrupted = 130;

}  // namespace dfpbf::app
