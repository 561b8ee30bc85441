#include "app/commands.h"

#include "engine/backend_factory.h"

#include <cstdio>

namespace dfpbf::app {

Scene load_scene_with_options(const SceneOptions& o) {
  std::vector<SceneOverride> overrides;
  // The dedicated flags are overrides like any other, applied before the --set ones so that a
  // --set given explicitly has the last word.
  if (!o.method.empty()) overrides.push_back({"solver.method", o.method});
  if (o.steps >= 0) overrides.push_back({"time.steps", std::to_string(o.steps)});
  if (o.duration > 0.0) {
    overrides.push_back({"time.steps", "0"});
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", o.duration);
    overrides.push_back({"time.duration", buf});
  }
  for (const std::string& s : o.sets) overrides.push_back(parse_override(s));
  return load_scene(o.scene_path, overrides);
}

PreparedRun prepare_run(const SceneOptions& o) {
  PreparedRun r;
  r.scene = load_scene_with_options(o);
  r.initial = sample_scene(r.scene);
  r.sampling_notes = describe_fluid_sampling(r.initial);
  for (std::size_t k = 0; k < r.initial.bodies.size(); ++k) {
    const BodySample& b = r.initial.bodies[k];
    // The body's own sample spacing (bodies[i].spacing), not the container's boundary.spacing:
    // a user who coarsened the walls sees here that the bodies kept theirs.
    const double spacing = r.scene.bodies[k].spacing;
    char line[300];
    if (b.dynamic)
      std::snprintf(line, sizeof line,
                    "body %zu '%s': dynamic, %zu boundary particles at spacing %.3g r, %.4g m^3, %.4g kg", k + 1,
                    b.name.c_str(), b.count, spacing, b.volume, b.mass);
    else
      std::snprintf(line, sizeof line, "body %zu '%s': static, %zu boundary particles at spacing %.3g r, %.4g m^3",
                    k + 1, b.name.c_str(), b.count, spacing, b.volume);
    r.sampling_notes.push_back(line);
  }
  BackendChoice choice = make_backend(o.backend, r.scene, r.initial);
  r.backend_name = choice.backend->name();
  r.backend_note = choice.note;
  r.boundary_count = choice.backend->boundary_count();
  r.cuda_device = choice.cuda_device;
  r.sim = std::make_unique<Simulation>(r.scene, std::move(choice.backend));
  r.sim->attach_bodies(r.initial);
  return r;
}

}  // namespace dfpbf::app
