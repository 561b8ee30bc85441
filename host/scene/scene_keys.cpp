// The scene keys, each declared once: the top level, the container, the boundary, the fluid
// blocks, the solver, the time stepping and the output here, the wind and the render section in
// scene_keys_wind_render.cpp. Defaults are the struct's (scene/scene.h): a key declares the member
// it fills, and what a default-constructed struct holds there is the key's default, except where
// a key says otherwise (omega and epsilon: the method's; time.dt_min: dt where dt is smaller).
// docs/scenes.md's key tables are printed from here (`dfpbf keys`).
#include "scene/scene_keys.h"

#include "engine/method_registry.h"
#include "scene/scene_key_builder.h"

#include <algorithm>
#include <cctype>

namespace dfpbf::keys {

std::string KeyInfo::name() const {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string shown_default(const ordered_json& v) {
  if (!v.is_array()) return v.dump();
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + shown_default(v[i]);
  return s + "]";
}

namespace {

// The scene name names the output folder (out/<name>/), so it must be one plain path part.
bool plain_name(const std::string& s) {
  if (s.empty() || s[0] == '.') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

Section<Scene> top_section() {
  Section<Scene> s;
  Declare<Scene> d(s);
  const std::string name_expect =
      "a non-empty name of letters, digits, '_', '-' and '.', not starting with '.' (it names the output folder)";
  Key<Scene>& name = required(d.add("name", "string", name_expect,
                                    "the scene's name; it names the output folder `out/<name>/`, hence one plain "
                                    "path part. The shipped scenes use their file's stem"));
  name.text = true;
  name.read = [name_expect](const json& v, Scene& t, const KeyState&) -> std::optional<Refusal> {
    if (!v.is_string() || !plain_name(v.get<std::string>())) return Refusal{name_expect, ""};
    t.name = v.get<std::string>();
    return std::nullopt;
  };
  name.write = [](const Scene& t) { return ordered_json(t.name); };
  d.text("description", &Scene::description, "free text for people");
  required(d.number("particle_radius", &Scene::particle_radius, positive(),
                    "r, m: fluid lattice spacing s = 2r, support radius h = 4r "
                    "([physics.md, notation](physics.md#notation-and-constants)); from 1e-6 to 1e3 "
                    "(1e-4 to 1e3 with `poly6_spiky`), in a scene that fits ([size](#what-the-loader-checks))"));
  d.number("rest_density", &Scene::rest_density, positive(), "ρ0, kg/m³");
  d.vec3("gravity", &Scene::gravity,
         "g, m/s², applied in the prediction (step 1 of [the step](physics.md#one-step-algorithm-a4))");
  finish(s, Scene{});
  return s;
}

Section<Box> container_section() {
  Section<Box> s{section_info("container", "object", Need::required,
                              "an object {\"min\": [x, y, z], \"max\": [x, y, z]}", "required",
                              "the closed box the fluid lives in"),
                 {}};
  Declare<Box> d(s);
  required(d.vec3("min", &Box::min, "lower corner, m; within 131072 r of the origin"));
  required(d.vec3("max", &Box::max,
                  "upper corner, m; greater than `min` on every axis, within 131072 r of the origin"));
  finish(s, Box{});
  return s;
}

Section<Scene> boundary_section() {
  Section<Scene> s{section_info("boundary", "object", Need::optional,
                               "an object {\"spacing\": number, \"volume_scale\": number or \"calibrated\", "
                               "\"clamp\": true or false}",
                               "every key its default", "how the container's walls are sampled and act"),
                   {}};
  Declare<Scene> d(s);
  d.number("spacing", &Scene::boundary_spacing, positive(),
           "distance between neighbouring boundary particles of the container's walls, in particle radii (1.0 "
           "means r, half the fluid spacing). The default 1.28 gives the paper's 34.8k dam-break box 105,846 "
           "particles, near its 106.2k. The boundary volumes adapt to the sampling density; a spacing of the order "
           "of h = 4r or more leaves holes the fluid can pass through, so keep it at 2 or below. Bodies have their "
           "own, `bodies[i].spacing`");
  // gamma of V_b = gamma / sum_k W_bk (docs/physics.md): "calibrated" leaves it to the solvers,
  // which compute it from the kernel and the two spacings.
  const std::string expect = "a positive number or \"calibrated\"";
  Key<Scene>& gamma = d.add("volume_scale", "number or `\"calibrated\"`", expect,
                            "γ in V_b = γ / Σ_k W_bk. `\"calibrated\"`: the solvers compute γ from the kernel and "
                            "the two spacings so that a resting lattice one spacing above a flat wall has exactly "
                            "ρ0 (about 0.70 for the cubic kernel at spacing r); a number sets γ itself, 1 being "
                            "plain Akinci et al. 2012 ([physics.md, notation](physics.md#notation-and-constants))");
  gamma.read = [expect](const json& v, Scene& t, const KeyState&) -> std::optional<Refusal> {
    if (v.is_string() && v.get<std::string>() == "calibrated") {
      t.boundary_volume_calibrated = true;
    } else if (finite_number(v) && v.get<double>() > 0.0) {
      t.boundary_volume_calibrated = false;
      t.boundary_volume_scale = v.get<double>();
    } else {
      return Refusal{expect, ""};
    }
    return std::nullopt;
  };
  gamma.write = [](const Scene& t) {
    return t.boundary_volume_calibrated ? ordered_json("calibrated") : ordered_json(t.boundary_volume_scale);
  };
  d.boolean("clamp", &Scene::clamp_to_container,
            "after each density iteration, clamp every predicted position to the container shrunk by r on every "
            "side (the collision response of Macklin & Müller; "
            "[physics.md, step 4.6](physics.md#one-step-algorithm-a4)), "
            "so that fast particles cannot tunnel through the single boundary layer; with bodies, also move every "
            "fluid particle that the density solve left inside a body's mesh (or less than 0.05 r out of it) to "
            "0.05 r beyond its face, along the nearest body particle's face normal, keeping its velocity but for "
            "its approach to the face ([physics.md, step 4.7](physics.md#one-step-algorithm-a4))");
  finish(s, Scene{});
  return s;
}

Section<FluidBlock> block_section() {
  Section<FluidBlock> s{section_info("fluid_blocks[i]", "object", Need::required,
                                     "an object {\"min\": [x, y, z], \"max\": [x, y, z], \"velocity\": [x, y, z]}",
                                     "", "one block of water"),
                        {}};
  Declare<FluidBlock> d(s);
  required(d.vec3("min", [](auto& b) -> auto& { return b.box.min; },
                  "lower corner of the block, m; inside the container"));
  required(d.vec3("max", [](auto& b) -> auto& { return b.box.max; },
                  "upper corner, m; greater than `min` on every axis, inside the container"));
  d.vec3("velocity", &FluidBlock::velocity, "initial velocity of every particle of the block, m/s");
  finish(s, FluidBlock{});
  return s;
}

// omega and epsilon: a number, or "default" for the method's own value (the method registry's),
// resolved here, after the overrides, so that --set solver.method=dfpbf on a scene with "default"
// gives omega 0. An absent key is "default".
void method_default(Declare<SolverSettings>& d, const char* name, double SolverSettings::*member,
                    double MethodDefaults::*value, const std::string& expect, std::string doc) {
  Key<SolverSettings>& k = d.add(name, "number or `\"default\"`", expect, std::move(doc));
  const auto resolve = [member, value](SolverSettings& t, const KeyState& s) {
    if (!s.ok("method")) return;
    if (const MethodEntry* m = builtin_methods().find(t.method)) t.*member = m->defaults.*value;
  };
  k.read = [resolve, member, expect](const json& v, SolverSettings& t, const KeyState& s) -> std::optional<Refusal> {
    if (v.is_string() && v.get<std::string>() == "default") {
      resolve(t, s);
    } else if (finite_number(v) && v.get<double>() >= 0.0) {
      t.*member = v.get<double>();
    } else {
      return Refusal{expect, ""};
    }
    return std::nullopt;
  };
  k.write = [member](const SolverSettings& t) { return ordered_json(t.*member); };
  k.fill = resolve;
  std::string each;
  for (const MethodEntry& m : builtin_methods().entries()) {
    each += (each.empty() ? "" : ", ") + m.name + " " + loader::fmt(m.defaults.*value);
  }
  k.fallback = "`\"default\"`: the method's (" + each + ")";
}

// An integer at least another key's value (max_density_iterations >= min_density_iterations). A
// default below it, in a scene that raises only the minimum, is refused as well.
void at_least(Declare<SolverSettings>& d, const char* name, int SolverSettings::*member, const std::string& min_name,
              int SolverSettings::*min_member, int floor, std::string doc) {
  const std::string bare = "an integer >= solver." + min_name;
  Key<SolverSettings>& k = d.add(name, "integer", bare, std::move(doc));
  const auto lowest = [=](const SolverSettings& t, const KeyState& s) {
    return s.ok(min_name) ? t.*min_member : floor;
  };
  const auto expect = [=](const SolverSettings& t, const KeyState& s) {
    return s.ok(min_name) ? bare + " (" + std::to_string(t.*min_member) + ")" : bare;
  };
  k.read = [=](const json& v, SolverSettings& t, const KeyState& s) -> std::optional<Refusal> {
    const std::optional<long long> n = as_integer(v);
    if (!n || *n < lowest(t, s) || *n > INT_MAX) return Refusal{expect(t, s), ""};
    t.*member = static_cast<int>(*n);
    return std::nullopt;
  };
  k.relation = [=](const SolverSettings& t, const KeyState& s) -> std::optional<Refusal> {
    if (t.*member < lowest(t, s)) return Refusal{expect(t, s), ""};
    return std::nullopt;
  };
  k.write = [member](const SolverSettings& t) { return ordered_json(t.*member); };
}

// The first half of the solver: the method and its two solvers' stop criteria.
void declare_solver_method(Declare<SolverSettings>& d) {
  d.choice("method", &SolverSettings::method, builtin_methods().names(),
           "the time-step method ([physics.md](physics.md#pbf)). `pbf`: PBF as the field runs it (SPlisHSPlasH's): "
           "C = max(ρ/ρ0 − 1, 0), its gradient denominator recomputed every iteration, no velocity solver. `rpbf`: "
           "the same with relaxation (paper Table 2). `dfpbf`: the paper's inequality constraints, α once a step, "
           "and the divergence-free velocity solver. `rdfpbf`: `dfpbf` with relaxation. `pbf_equality`: Macklin & "
           "Müller 2013's equality constraint, which does not reach η on the dam breaks. `dfsph`: Bender & Koschier's "
           "DFSPH (divergence and constant-density solvers on the velocities, each warm started; no rigid bodies)");
  method_default(d, "omega", &SolverSettings::omega, &MethodDefaults::omega, "a number >= 0 or \"default\"",
                 "ω, the relaxation factor of eq. (13) and (21): every correction is applied as (1 + ω) Δ. "
                 "`\"default\"`, resolved after the [overrides](#overrides): `--set solver.method=dfpbf` on a "
                 "scene with `\"default\"` runs with ω = 0");
  d.number("density_error", &SolverSettings::density_error, positive(),
           "η: the density solver stops once the mean over fluid particles of max(ρ/ρ0 − 1, 0) is at most η "
           "(1e-4 = 0.01 %, the paper's Table 1/2 setting)");
  d.number("divergence_error", &SolverSettings::divergence_error, positive(),
           "η_v: the velocity solver stops once Δt times the mean of max(C^v, 0) is at most η_v (1e-3 = 0.1 %, "
           "the paper's)");
  d.integer("min_density_iterations", &SolverSettings::min_density_iterations, 1, INT_MAX, "",
            "the density solver runs at least this many iterations");
  at_least(d, "max_density_iterations", &SolverSettings::max_density_iterations, "min_density_iterations",
           &SolverSettings::min_density_iterations, 1, "and at most this many");
  d.integer("min_velocity_iterations", &SolverSettings::min_velocity_iterations, 0, INT_MAX, "",
            "the velocity solver's least number of iterations (`dfpbf`, `rdfpbf` only)");
  at_least(d, "max_velocity_iterations", &SolverSettings::max_velocity_iterations, "min_velocity_iterations",
           &SolverSettings::min_velocity_iterations, 0, "its most (0 and 0 switch it off)");
}

Section<SolverSettings> solver_section() {
  Section<SolverSettings> s{section_info("solver", "object", Need::optional,
                                         "an object of solver parameters (docs/scenes.md, \"solver\")",
                                         "every key its default", "the solver's parameters"),
                            {}};
  Declare<SolverSettings> d(s);
  declare_solver_method(d);
  method_default(d, "epsilon", &SolverSettings::epsilon, &MethodDefaults::epsilon,
                 "a number >= 0 (in units of D0) or \"default\"",
                 "ε added to the constraint-gradient denominator of α (eq. 11), in units of D0, the denominator of "
                 "a particle inside the resting lattice, so that one value means the same at any particle radius "
                 "([physics.md](physics.md#notation-and-constants)); `\"default\"` is resolved after the overrides "
                 "like `omega`");
  d.choice("kernel", &SolverSettings::kernel, {to_string(KernelKind::cubic), to_string(KernelKind::poly6_spiky)},
           "`cubic`: the cubic spline for W and ∇W. `poly6_spiky`: Poly6 for W, Spiky for ∇W (classic PBF) "
           "([physics.md, kernels](physics.md#notation-and-constants))");
  d.number("viscosity", &SolverSettings::viscosity, non_negative(),
           "ν of eq. (6), m²/s: an artificial viscosity that smooths the velocity field after the density solve "
           "(step 6); 0 switches it off. The paper gives no value; the shipped scenes use 1e-3, a numerical damping "
           "of particle noise");
  d.number("scorr_k", &SolverSettings::scorr_k, non_negative(),
           "k of Macklin's tensile-instability term s_corr = −k (W_ij / W(Δq·h))^n, in the units of λ "
           "([physics.md step 4.5](physics.md#one-step-algorithm-a4)), the PBF family only; 0 switches it off");
  d.number("scorr_n", &SolverSettings::scorr_n, positive(), "n of s_corr");
  const Rule open_unit{"a number in (0, 1)", [](double x) { return x > 0.0 && x < 1.0; }};
  const Rule share{"a number in [0, 1]", [](double x) { return x >= 0.0 && x <= 1.0; }};
  d.number("scorr_dq", &SolverSettings::scorr_dq, open_unit,
           "Δq of s_corr as a fraction of the support radius h");
  d.number("warm_start", &SolverSettings::warm_start, share,
           "θ: the share of the last step's density multipliers each step starts from "
           "([physics.md](physics.md#one-step-algorithm-a4), step 4). 0 is the paper's solver; 0.5 takes 39 % "
           "fewer density iterations on the 73.4k tall dam break and 73 % fewer at 1M "
           "([bench/RESULTS.md](../bench/RESULTS.md)); 1 is unstable");
  d.number("warm_start_cap", &SolverSettings::warm_start_cap, non_negative(),
           "the most a carried multiplier may push, as the compression it would correct in a particle inside the "
           "resting lattice ([physics.md](physics.md#one-step-algorithm-a4), step 4): deep in a tall column the "
           "carried pushes grow with the depth, and carried into a step whose neighbours have moved they leave "
           "particle-sized noise (the 1M dam break blew up with θ = 0.5 and no cap). 0 is no cap");
  d.number("max_correction", &SolverSettings::max_correction, non_negative(),
           "the density solver's trust region, in particle radii: a particle's correction in one iteration is "
           "shortened to at most this length ([physics.md](physics.md#a-step-that-cannot-explode)); 0 is no bound, "
           "the paper's solver");
  d.number("max_density_error", &SolverSettings::max_density_error, non_negative(),
           "the density solver also iterates while the largest ρ/ρ0 − 1 is above this "
           "([physics.md, step 4](physics.md#one-step-algorithm-a4)): the mean error of η can hide one particle "
           "several per cent compressed at an impact. 0 is the paper's rule alone");
  d.choice("acceleration", &SolverSettings::acceleration, {"none", "chebyshev"},
           "the density solver's iterations: `none`, the paper's relaxed Jacobi; `chebyshev`, the same with "
           "Wang's (2015) Chebyshev semi-iterative extrapolation, which carries a correction across a tall column in "
           "fewer iterations ([physics.md](physics.md#chebyshev-acceleration)); the position-based methods without "
           "dynamic bodies");
  d.number("chebyshev_rho", &SolverSettings::chebyshev_rho, open_unit,
           "ρ of the Chebyshev weights, the Jacobi iteration's spectral radius as estimated: higher extrapolates "
           "further (fewer iterations in tall columns, a larger largest density)");
  d.integer("chebyshev_delay", &SolverSettings::chebyshev_delay, 1, INT_MAX, "",
            "plain Jacobi iterations before the Chebyshev weights start (Wang's S)");
  d.boolean("chebyshev_restart", &SolverSettings::chebyshev_restart,
            "start the Chebyshev weights again, after `chebyshev_delay` plain iterations, wherever the mean density "
            "error grows to 1.5 times its smallest since the last start or the trust region shortens a correction "
            "(an adaptive restart, [physics.md](physics.md#chebyshev-acceleration)); false is Wang's sequence "
            "unbroken, which blew up the 1M tall dam break at its second step");
  d.boolean("chebyshev_adaptive_start", &SolverSettings::chebyshev_adaptive_start,
            "after `chebyshev_delay`, hold the weights back (plain iterations, at most 6 more) while the mean density "
            "error is above 10 `density_error` or fell to under half the last one: a large compression being removed "
            "is not what the weights assume ([physics.md](physics.md#chebyshev-acceleration)); false starts them "
            "after the delay whatever the error");
  d.boolean("coarse_correction", &SolverSettings::coarse_correction,
            "before the density iterations, move every particle once down the pressure of a problem on the "
            "neighbour grid's cells whose source is the cells' density error ([physics.md](physics.md#the-coarse-"
            "correction)): relaxed Jacobi carries a correction one particle layer an iteration, this carries it "
            "across the fluid at once. The position-based methods without dynamic bodies");
  const Rule sor{"a number in (0, 2)", [](double x) { return x > 0.0 && x < 2.0; }};
  d.integer("coarse_sweeps", &SolverSettings::coarse_sweeps, 1, 100000, "an integer in [1, 100000]",
            "red-black projected SOR sweeps of the coarse correction's pressure problem, from the last step's "
            "pressure");
  d.number("coarse_omega", &SolverSettings::coarse_omega, sor, "the relaxation factor of those sweeps");
  finish(s, SolverSettings{});
  return s;
}

// The default lower clamp is 1e-4 s, or dt itself where dt is smaller still, so that a scene
// with a very small fixed dt need not spell dt_min out.
void declare_dt_min(Declare<TimeSettings>& d) {
  Key<TimeSettings>& k = d.number("dt_min", &TimeSettings::dt_min, positive(), "the CFL step's lower clamp, s");
  k.allowed = "a positive number <= time.dt";
  k.fallback = "`" + shown_default(ordered_json(TimeSettings{}.dt_min)) + "`, or `dt` where `dt` is smaller";
  k.fill = [](TimeSettings& t, const KeyState&) { t.dt_min = std::min(TimeSettings{}.dt_min, t.dt); };
  Declare<TimeSettings>::at_most(k, "dt", &TimeSettings::dt_min, &TimeSettings::dt, "time.dt");
}

Section<TimeSettings> time_section() {
  Section<TimeSettings> s{section_info("time", "object", Need::required, "an object with at least \"dt\" (the step, s)",
                                       "required", "time stepping and run length"),
                          {}};
  Declare<TimeSettings> d(s);
  d.choice("mode", &TimeSettings::mode, {to_string(TimeStepMode::fixed), to_string(TimeStepMode::cfl)},
           "`fixed`: every step is `dt`. `cfl`: Δt = clamp(c · 0.4 · 2r / max|v|, `dt_min`, `dt`) "
           "([physics.md, step 0](physics.md#one-step-algorithm-a4))");
  required(d.number("dt", &TimeSettings::dt, positive(),
                    "the fixed step, and the upper clamp of the CFL step, s (0.005 in the paper's runs); at most 10, "
                    "and a first step in which gravity alone moves a particle less than the container's largest "
                    "extent"));
  d.number("cfl_factor", &TimeSettings::cfl_factor, positive(), "c in the CFL step");
  declare_dt_min(d);
  d.number("duration", &TimeSettings::duration, positive(),
           "simulated time to run, s; at most 1e9 steps of `dt` (of `dt_min` in `cfl` mode)");
  d.integer("steps", &TimeSettings::steps, 0, INT_MAX, "",
            "when > 0, run exactly this many steps instead of `duration` (at most 1e9)");
  d.number("max_courant", &TimeSettings::max_courant, non_negative(),
           "sub-steps: a step in which the fastest particle would move more than this many lattice spacings 2r is "
           "split into equal sub-steps that do not ([physics.md, step 0](physics.md#one-step-algorithm-a4)); 0 "
           "switches sub-steps off. Outputs still count whole steps");
  d.integer("max_substeps", &TimeSettings::max_substeps, 1, 1024, "an integer in [1, 1024]",
            "the most sub-steps a step is split into");
  finish(s, TimeSettings{});
  return s;
}

Section<OutputSettings> output_section() {
  Section<OutputSettings> s{section_info("output", "object", Need::optional, "an object {\"vtk_every\": integer}",
                                         "every key its default", "optional particle exports"),
                            {}};
  Declare<OutputSettings> d(s);
  d.integer("vtk_every", &OutputSettings::vtk_every, 0, INT_MAX, "",
            "write the particles as a VTK file every K steps; 0 writes none");
  finish(s, OutputSettings{});
  return s;
}

Declarations declare_all() {
  Declarations d;
  d.top = top_section();
  d.container = container_section();
  d.boundary = boundary_section();
  d.blocks = section_info("fluid_blocks", "array", Need::required,
                          "a non-empty array of blocks {\"min\": [x, y, z], \"max\": [x, y, z], "
                          "\"velocity\": [x, y, z]}",
                          "required", "the water at t = 0: one block or more");
  d.block = block_section();
  d.bodies = section_info("bodies", "array", Need::optional,
                          "an array of bodies {\"mesh\": \"file.obj\", \"position\": [x, y, z], ...}", "`[]`: none",
                          "rigid bodies, static or dynamic, sampled into boundary particles "
                          "([physics.md, rigid bodies](physics.md#rigid-bodies))");
  d.body = body_section();
  d.wind = wind_section();
  d.pulse = pulse_section();
  d.solver = solver_section();
  d.time = time_section();
  d.output = output_section();
  d.render = render_section();
  d.camera = camera_section();
  return d;
}

SchemaNode leaf_of(const KeyInfo& k) { return SchemaNode{k.name(), SchemaNode::leaf, &k, {}}; }

template <class T>
SchemaNode node_of(const Section<T>& s) {
  SchemaNode n{s.info.name(), SchemaNode::object, &s.info, {}};
  for (const Key<T>& k : s.keys) n.children.push_back(leaf_of(k));
  return n;
}

// The order here is the file order: that of the printer, of the docs and of the suggestions.
SchemaNode build_schema() {
  const Declarations& d = declarations();
  SchemaNode root{"", SchemaNode::object, nullptr, {}};
  for (const Key<Scene>& k : d.top.keys) root.children.push_back(leaf_of(k));
  root.children.push_back(node_of(d.container));
  root.children.push_back(node_of(d.boundary));
  SchemaNode element = node_of(d.block);
  element.name = "[]";
  root.children.push_back(SchemaNode{"fluid_blocks", SchemaNode::array, &d.blocks, {element}});
  SchemaNode body = node_of(d.body);
  body.name = "[]";
  root.children.push_back(SchemaNode{"bodies", SchemaNode::array, &d.bodies, {body}});
  SchemaNode wind = node_of(d.wind);
  wind.children.push_back(node_of(d.pulse));
  root.children.push_back(wind);
  root.children.push_back(node_of(d.solver));
  root.children.push_back(node_of(d.time));
  root.children.push_back(node_of(d.output));
  SchemaNode render = node_of(d.render);
  render.children.insert(render.children.begin(), node_of(d.camera));
  root.children.push_back(render);
  return root;
}

void walk(const SchemaNode& node, std::vector<const KeyInfo*>& out) {
  for (const SchemaNode& c : node.children) {
    if (c.name != "[]") out.push_back(c.info);
    walk(c, out);
  }
}

}  // namespace

const Declarations& declarations() {
  static const Declarations d = declare_all();
  return d;
}

const SchemaNode& schema() {
  static const SchemaNode root = build_schema();
  return root;
}

const SchemaNode* find_child(const SchemaNode& node, const std::string& key) {
  for (const SchemaNode& c : node.children) {
    if (c.name == key) return &c;
  }
  return nullptr;
}

const std::vector<const KeyInfo*>& all_keys() {
  static const std::vector<const KeyInfo*> list = [] {
    std::vector<const KeyInfo*> out;
    walk(schema(), out);
    return out;
  }();
  return list;
}

}  // namespace dfpbf::keys
