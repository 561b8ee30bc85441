// The section readers: each reads its section's declared keys (scene_keys.h) with read_keys and
// adds the checks that tie a section's values together or to another section's (a block inside
// the container, a camera that looks somewhere, one pulse form). An absent optional section reads
// as an empty one, so that its keys take their defaults, the method's omega included.
#include "scene/scene_reader.h"

#include "engine/method_registry.h"
#include "scene/mesh.h"
#include "scene/mesh_properties.h"
#include "scene/precision_bounds.h"
#include "scene/scene_size.h"
#include "scene/time_bounds.h"

#include <filesystem>
#include <optional>

namespace dfpbf::loader {

namespace {

using keys::declarations;

const json& empty_object() {
  static const json e = json::object();
  return e;
}

bool above_on_every_axis(const glm::dvec3& hi, const glm::dvec3& lo) {
  return hi.x > lo.x && hi.y > lo.y && hi.z > lo.z;
}

// Whether the container is valid (the blocks and the wind's bottom are checked against it).
bool read_container(Reader& rd, const json& root, Box& out) {
  const auto& sec = declarations().container;
  const json* c = rd.section(root, sec.info);
  if (!c) return false;
  Box box;
  const keys::KeyState st = read_keys(rd, *c, sec.info.path, sec.keys, box);
  if (!st.failed.empty()) return false;
  if (!above_on_every_axis(box.max, box.min)) {
    rd.fail("container.max", "[x, y, z] greater than container.min " + fmt(box.min) + " on every axis", c->at("max"));
    return false;
  }
  out = box;
  return true;
}

// One block; touching a wall is fine, and so is overlapping another block: the fluid is one
// lattice kept a spacing from the walls, and a point is taken once (sampling.h).
void read_block(Reader& rd, const json& bj, const std::string& p, const Box* container, const double* radius,
                Scene& scene) {
  const auto& sec = declarations().block;
  if (!bj.is_object()) {
    rd.fail(p, sec.info.allowed, bj);
    return;
  }
  FluidBlock block;
  if (!read_keys(rd, bj, p, sec.keys, block).failed.empty()) return;
  const glm::dvec3 lo = block.box.min, hi = block.box.max;
  if (!above_on_every_axis(hi, lo)) {
    rd.fail(p + ".max", "[x, y, z] greater than " + p + ".min " + fmt(lo) + " on every axis", bj.at("max"));
    return;
  }
  bool ok = true;
  if (container) {
    const Box& c = *container;
    const bool inside = lo.x >= c.min.x && lo.y >= c.min.y && lo.z >= c.min.z && hi.x <= c.max.x &&
                        hi.y <= c.max.y && hi.z <= c.max.z;
    if (!inside) {
      rd.fail_text(p, "expected a block inside the container " + fmt_box(c.min, c.max) + ", got " + fmt_box(lo, hi));
      ok = false;
    }
  }
  if (radius) {
    const double s = 2.0 * *radius;
    const glm::dvec3 e = hi - lo;
    if (!(e.x > s && e.y > s && e.z > s)) {
      rd.fail_text(p, "expected a block that holds at least one particle, longer than the lattice spacing 2r = " +
                          fmt(s) + " on every axis, got extent " + fmt(e));
      ok = false;
    }
  }
  if (ok) scene.fluid_blocks.push_back(block);
}

// container and radius: null where they are broken (the checks that use them are left out).
void read_blocks(Reader& rd, const json& root, const Box* container, const double* radius, Scene& scene) {
  const keys::KeyInfo& info = declarations().blocks;
  const json* blocks = Reader::member(root, info.name());
  if (!blocks) {
    rd.missing(info.path, info.allowed);
  } else if (!blocks->is_array() || blocks->empty()) {
    rd.fail(info.path, info.allowed, *blocks);
  } else {
    for (std::size_t i = 0; i < blocks->size(); ++i) {
      read_block(rd, (*blocks)[i], info.path + "[" + std::to_string(i) + "]", container, radius, scene);
    }
  }
}

// A relative mesh name is the scene file's neighbour, so that a scene and its meshes move together.
std::string mesh_file(const std::string& scene_origin, const std::string& mesh) {
  const std::filesystem::path m(mesh);
  if (m.is_absolute()) return mesh;
  return (std::filesystem::path(scene_origin).parent_path() / m).lexically_normal().string();
}

// One body: its keys, then its mesh: readable, closed, consistently oriented, and once placed
// inside the container (container: null where it is broken).
void read_body(Reader& rd, const json& bj, const std::string& p, std::size_t index, const Box* container,
               Scene& scene) {
  const auto& sec = declarations().body;
  if (!bj.is_object()) {
    rd.fail(p, sec.info.allowed, bj);
    return;
  }
  RigidBodySettings body;
  if (!read_keys(rd, bj, p, sec.keys, body).failed.empty()) return;
  if (body.name.empty()) body.name = "body" + std::to_string(index + 1);
  body.mesh_path = mesh_file(rd.origin(), body.mesh);
  try {
    TriangleMesh mesh = load_obj_mesh(body.mesh_path);
    check_closed_and_oriented(mesh, body.mesh_path);
    mesh = placed(mesh, MeshPlacement{body.position, body.rotation, body.scale});
    const MeshBounds bounds = mesh_bounds(mesh);
    const glm::dvec3 lo = bounds.min, hi = bounds.max;
    if (container && !(above_on_every_axis(lo, container->min - 1e-12) && above_on_every_axis(container->max + 1e-12, hi))) {
      rd.fail_text(p, "expected the placed mesh inside the container " + fmt_box(container->min, container->max) +
                          ", got one spanning " + fmt_box(lo, hi) + " (see position, rotation and scale)");
      return;
    }
  } catch (const MeshError& e) {
    rd.fail_text(p + ".mesh", e.what());
    return;
  }
  scene.bodies.push_back(body);
}

void read_bodies(Reader& rd, const json& root, const Box* container, Scene& scene) {
  const keys::KeyInfo& info = declarations().bodies;
  const json* bodies = Reader::member(root, info.name());
  if (!bodies) return;
  if (!bodies->is_array()) {
    rd.fail(info.path, info.allowed, *bodies);
    return;
  }
  for (std::size_t i = 0; i < bodies->size(); ++i)
    read_body(rd, (*bodies)[i], info.path + "[" + std::to_string(i) + "]", i, container, scene);
}

// Giving keys of both forms is an error; a form's keys are all required.
void read_pulse(Reader& rd, const json& pj, WindPulse& out) {
  const auto& sec = declarations().pulse;
  bool seconds = false, steps = false;
  for (const keys::Key<WindPulse>& k : sec.keys) {
    if (!Reader::member(pj, k.name())) continue;
    (k.group == "seconds" ? seconds : steps) = true;
  }
  if (seconds && steps) {
    rd.fail_text(sec.info.path, "expected either period and width (seconds) or a3_period and a3_pulse_width "
                                "(Algorithm A3's steps), got both forms");
  } else if (!seconds && !steps) {
    rd.fail(sec.info.path, "{\"period\": s, \"width\": s} or {\"a3_period\": n, \"a3_pulse_width\": steps}", pj);
  } else {
    WindPulse pulse;
    pulse.form = seconds ? WindPulseForm::seconds : WindPulseForm::steps;
    if (read_keys(rd, pj, sec.info.path, sec.keys, pulse, seconds ? "seconds" : "steps").failed.empty()) out = pulse;
  }
}

// With the wind off only the keys present are checked, so that --set wind.enabled=false turns
// the wind off in any scene, and creates a valid section where there was none. floor_z: the
// container's floor, the default bottom (nullopt when the container is broken).
void read_wind(Reader& rd, const json& root, std::optional<double> floor_z, WindSettings& out) {
  const auto& d = declarations();
  const json* w = rd.section(root, d.wind.info);
  if (!w) return;  // no section, no wind
  out.bottom = floor_z.value_or(0.0);
  read_keys(rd, *w, d.wind.info.path, d.wind.keys, out);
  if (const json* pj = rd.section(*w, d.pulse.info)) read_pulse(rd, *pj, out.pulse);
}

// A camera is taken whole or not at all: its look_at must differ from its position, and its up
// must not be parallel to the view direction.
void read_camera(Reader& rd, const json& r, RenderSettings& out) {
  const auto& sec = declarations().camera;
  const json* c = rd.section(r, sec.info);
  if (!c) return;
  RenderCamera cam;
  const keys::KeyState st = read_keys(rd, *c, sec.info.path, sec.keys, cam);
  bool ok = st.failed.empty();
  if (st.ok("position") && st.ok("look_at")) {
    const glm::dvec3 d = cam.look_at - cam.position;
    const glm::dvec3& up = cam.up;
    if (!(d.x * d.x + d.y * d.y + d.z * d.z > 1e-18)) {
      rd.fail("render.camera.look_at", "a point other than render.camera.position " + fmt(cam.position),
              c->at("look_at"));
      ok = false;
    } else if (st.ok("up")) {
      const glm::dvec3 x{d.y * up.z - d.z * up.y, d.z * up.x - d.x * up.z, d.x * up.y - d.y * up.x};
      const double dd = d.x * d.x + d.y * d.y + d.z * d.z, uu = up.x * up.x + up.y * up.y + up.z * up.z;
      if (!(x.x * x.x + x.y * x.y + x.z * x.z > 1e-12 * dd * uu)) {
        const json* given = Reader::member(*c, "up");
        rd.fail_text("render.camera.up", "expected a direction not parallel to the view direction look_at - position " +
                                             fmt(d) + ", got " + (given ? shown(*given) : fmt(up) + " (the default)"));
        ok = false;
      }
    }
  }
  if (ok) out.camera = cam;
}

void read_render(Reader& rd, const json& root, RenderSettings& out) {
  const auto& sec = declarations().render;
  const json* r = rd.section(root, sec.info);
  if (r) read_camera(rd, *r, out);
  read_keys(rd, r ? *r : empty_object(), sec.info.path, sec.keys, out);
}

template <class T>
void read_optional(Reader& rd, const json& root, const keys::Section<T>& sec, T& out) {
  const json* s = rd.section(root, sec.info);
  read_keys(rd, s ? *s : empty_object(), sec.info.path, sec.keys, out);
}

// Unknown keys first: a misspelled key would otherwise also show up as a missing one.
void refuse_unknown_keys(Reader& rd, const json& root) {
  std::vector<std::string> unknown;
  find_unknown_keys(root, keys::schema(), "", rd.origin(), [&rd](const std::string& p) { return rd.note(p); },
                    unknown);
  if (!unknown.empty()) throw_all(unknown);
}

// A solver option of the position-based methods that does not couple dynamic bodies: refused,
// at `key`, with dfsph and with any dynamic body. `does` says what the value does ("true
// corrects"), `value` names it, `off` is the value to use instead.
void refuse_with_dfsph_or_dynamic_bodies(Reader& rd, const Scene& scene, const std::string& key,
                                         const std::string& does, const std::string& value, const std::string& off) {
  if (scene.solver.method == "dfsph")
    rd.fail_text(key, does + " the position-based density solvers, and solver.method is dfsph; use " + off +
                          " with it");
  for (const RigidBodySettings& b : scene.bodies)
    if (b.dynamic) {
      rd.fail_text(key, value + " does not couple dynamic bodies (body '" + b.name + "' is dynamic); use " + off +
                            ", or make the bodies static");
      break;
    }
}

// Bounds of the scene as a whole, once every value is valid, so that run, compare and bench all
// refuse before anything is sampled or allocated: lengths the engine's floats can hold
// (scene/precision_bounds.h), a time step and a step count that can end (scene/time_bounds.h),
// and particles, grid cells and memory this engine and this machine can hold (scene/scene_size.h).
void check_bounds(Reader& rd, const Scene& scene) {
  // A method that couples no rigid bodies (its registry entry says) refuses a scene with bodies
  // rather than letting the fluid run through them.
  const MethodEntry* method = builtin_methods().find(scene.solver.method);
  if (method && !method->rigid_bodies && !scene.bodies.empty()) {
    std::string others;
    for (const MethodEntry& m : builtin_methods().entries())
      if (m.rigid_bodies) others += (others.empty() ? "" : ", ") + m.name;
    rd.fail_text("solver.method", "method " + method->name + " couples no rigid bodies, and the scene has " +
                                      std::to_string(scene.bodies.size()) + " in 'bodies'; run it with one of " +
                                      others + ", or without the bodies");
  }
  // Chebyshev extrapolation and the coarse correction move particles past what the multipliers
  // applied, which the forces on dynamic bodies are summed from, and DFSPH has solvers of its own.
  if (scene.solver.acceleration == "chebyshev")
    refuse_with_dfsph_or_dynamic_bodies(rd, scene, "solver.acceleration", "\"chebyshev\" accelerates", "\"chebyshev\"",
                                        "\"none\"");
  if (scene.solver.coarse_correction)
    refuse_with_dfsph_or_dynamic_bodies(rd, scene, "solver.coarse_correction", "true corrects", "true", "false");
  for (const SceneProblem& p : precision_problems(scene)) rd.fail_text(p.key, p.text);
  for (const SceneProblem& p : time_bound_problems(scene)) rd.fail_text(p.key, p.text);
  if (auto p = size_problem(scene, estimate_scene_size(scene), machine_size_limits())) rd.fail_text(p->key, p->text);
}

}  // namespace

Scene read_scene(const json& root, const std::string& origin, const std::vector<AppliedOverride>& overridden) {
  Reader rd(origin, overridden);
  Scene scene;
  scene.source_path = origin;
  if (!root.is_object()) {
    rd.fail_top("expected a JSON object at the top level, got " + shown(root));
    throw_all(rd.errors());
  }
  refuse_unknown_keys(rd, root);

  const auto& d = declarations();
  const keys::KeyState top = read_keys(rd, root, "", d.top.keys, scene);
  const bool container_ok = read_container(rd, root, scene.container);
  read_optional(rd, root, d.boundary, scene);
  read_blocks(rd, root, container_ok ? &scene.container : nullptr,
              top.ok("particle_radius") ? &scene.particle_radius : nullptr, scene);
  read_bodies(rd, root, container_ok ? &scene.container : nullptr, scene);
  read_wind(rd, root, container_ok ? std::optional<double>(scene.container.min.z) : std::nullopt, scene.wind);
  read_optional(rd, root, d.solver, scene.solver);
  if (const json* t = rd.section(root, d.time.info)) read_keys(rd, *t, d.time.info.path, d.time.keys, scene.time);
  read_optional(rd, root, d.output, scene.output);
  read_render(rd, root, scene.render);

  if (!rd.errors().empty()) throw_all(rd.errors());
  check_bounds(rd, scene);
  if (!rd.errors().empty()) throw_all(rd.errors());
  return scene;
}

}  // namespace dfpbf::loader
