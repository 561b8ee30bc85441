// dfpbf: divergence-free position based fluids for wind-driven waves (the command line).
#include "app/commands.h"
#include "engine/method_registry.h"
#include "scene/scene_printer.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

using namespace dfpbf::app;

namespace {
void add_scene_options(CLI::App* cmd, SceneOptions& o, bool with_backend = true) {
  cmd->add_option("scene", o.scene_path, "scene file (JSON, see docs/scenes.md)")->required();
  if (with_backend)
    cmd->add_option("--backend", o.backend, "auto, cpu or cuda")->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  std::string methods;
  for (const std::string& m : dfpbf::builtin_methods().names()) methods += (methods.empty() ? "" : ", ") + m;
  cmd->add_option("--method", o.method, methods + " (overrides solver.method)");
  auto* steps = cmd->add_option("--steps", o.steps, "number of steps (overrides time.steps)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", o.duration, "simulated seconds (overrides time.duration)")
      ->check(CLI::PositiveNumber)->excludes(steps);
  cmd->add_option("--set", o.sets, "override a scene key: --set solver.omega=0.2 (repeatable)");
}

// The run subcommand's own options; print_scene: --print-scene.
CLI::App* add_run_command(CLI::App& app, RunOptions& run, bool& no_frames, bool& print_scene) {
  auto* run_cmd = app.add_subcommand("run", "run a scene and write DIR/metrics.csv (and VTK files on request)");
  add_scene_options(run_cmd, run.scene);
  run_cmd->add_option("--out", run.out_dir, "output folder (default out/<scene name>)");
  run_cmd->add_option("--vtk-every", run.vtk_every, "write particles as VTK every K steps (0 = never)")->check(CLI::NonNegativeNumber);
  run_cmd->add_flag("--quiet", run.quiet, "no progress line");
  run_cmd->add_option("--fps", run.fps, "frames per simulated second (DIR/frames/frame_NNNNN.png; default the scene's render.fps, 30)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--width", run.width, "frame width in pixels")->check(CLI::Range(1, 8192))->capture_default_str();
  run_cmd->add_option("--height", run.height, "frame height in pixels")->check(CLI::Range(1, 8192))->capture_default_str();
  run_cmd->add_option("--speed-max", run.speed_max, "speed at the top of the colour map, m/s (default the scene's render.speed_max, else sqrt(2 g H))")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--style", run.style, "how the fluid looks: particles (lit spheres by speed) or water "
                                            "(default the scene's render.style)")
      ->check(CLI::IsMember({"particles", "water"}));
  run_cmd->add_flag("--no-frames", no_frames, "write no frames (DIR/frames/)");
  run_cmd->add_flag("--print-scene", print_scene,
                    "print the scene as loaded (overrides applied, every default filled in) as JSON and exit "
                    "without running");
  return run_cmd;
}

CLI::App* add_bench_command(CLI::App& app, BenchOptions& bench) {
  bench.scene.steps = 50;
  auto* bench_cmd = app.add_subcommand("bench", "time each phase (medians) and write a CSV");
  add_scene_options(bench_cmd, bench.scene);
  bench_cmd->add_option("--warmup", bench.warmup, "steps run before timing")->check(CLI::NonNegativeNumber)->capture_default_str();
  bench_cmd->add_option("--csv", bench.csv_path, "CSV file (default out/bench/<scene>-<backend>.csv)");
  bench_cmd->add_flag("--render", bench.render, "also time the frame path: --frames frames of the last state "
                                                "(particles to GL, draw, read-back, PNG)");
  auto* render_only = bench_cmd->add_flag("--render-only", bench.render_only,
                                          "time only the frame path, on the initial state (no steps)");
  bench_cmd->add_option("--style", bench.style, "frame style with --render: particles or water (default the scene's "
                                                "render.style)")
      ->check(CLI::IsMember({"particles", "water"}));
  bench_cmd->add_option("--frames", bench.frames, "frames timed with --render")->check(CLI::PositiveNumber)->capture_default_str();
  bench_cmd->add_option("--width", bench.width, "frame width with --render")->check(CLI::Range(1, 8192))->capture_default_str();
  bench_cmd->add_option("--height", bench.height, "frame height with --render")->check(CLI::Range(1, 8192))->capture_default_str();
  bench_cmd->add_option("--frames-dir", bench.frames_dir, "where --render writes its PNGs (default out/bench/<scene>-frames)");
  (void)render_only;
  return bench_cmd;
}

// run --print-scene: the scene as the run would see it, printed instead of run; nothing is
// sampled or written.
int print_scene_command(const SceneOptions& o) {
  std::fputs(dfpbf::scene_to_json_text(load_scene_with_options(o)).c_str(), stdout);
  return kExitOk;
}

// dfpbf keys [SECTION]: docs/scenes.md's key tables, as the declarations give them.
int keys_command(const std::string& section) {
  if (!section.empty()) {
    std::fputs(dfpbf::key_table_block(section == "top" ? "" : section).c_str(), stdout);
    return kExitOk;
  }
  for (const std::string& s : dfpbf::key_table_sections()) std::fputs(dfpbf::key_table_block(s).c_str(), stdout);
  return kExitOk;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dfpbf: divergence-free position based fluids for wind-driven waves"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "dfpbf 0.1.0");

  RunOptions run;
  bool no_frames = false, print_scene = false;
  auto* run_cmd = add_run_command(app, run, no_frames, print_scene);

  CompareOptions cmp;
  cmp.scene.steps = 20;
  auto* cmp_cmd = app.add_subcommand("compare", "run the engine and the double-precision reference side by side");
  add_scene_options(cmp_cmd, cmp.scene);
  cmp_cmd->add_option("--tolerance", cmp.tolerance_radii, "largest position difference allowed, in particle radii")
      ->check(CLI::PositiveNumber)->capture_default_str();

  BenchOptions bench;
  auto* bench_cmd = add_bench_command(app, bench);

  app.add_subcommand("info", "print the build's features and the devices found");

  std::string key_section;
  auto* keys_cmd = app.add_subcommand("keys", "print the scene keys with their defaults (docs/scenes.md's tables)");
  keys_cmd->add_option("section", key_section, "one section: top, container, boundary, fluid_blocks[i], wind, "
                                               "wind.pulse, solver, time, output, render, render.camera");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  try {
    if (run_cmd->parsed()) {
      if (print_scene) return print_scene_command(run.scene);
      run.frames = !no_frames;
      return run_command(run);
    }
    if (cmp_cmd->parsed()) return compare_command(cmp);
    if (bench_cmd->parsed()) return bench_command(bench);
    if (keys_cmd->parsed()) return keys_command(key_section);
    return info_command();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dfpbf: error: %s\n", e.what());
    return kExitBadInput;
  }
}
