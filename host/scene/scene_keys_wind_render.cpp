// The scene keys of the wind section (the paper's section 3; scene/wind_settings.h) and of the
// render section (scene/render_settings.h), declared like the others (scene_keys.cpp).
#include "scene/scene_key_builder.h"

#include <chrono>
#include <cstdint>

namespace dfpbf::keys {

namespace {

// Milliseconds of the system clock, as the paper seeds its noise, kept to 31 bits so that the
// seed reads back as a scene number (--set wind.seed=N repeats the run).
uint32_t millisecond_clock_seed() {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return static_cast<uint32_t>(static_cast<unsigned long long>(ms) % 2147483648ull);
}

// Keys a blowing wind must name; with the wind off they may be left out.
Key<WindSettings>& with_wind(Key<WindSettings>& k) {
  k.need = Need::with_wind;
  k.needed = [](const WindSettings& w) { return w.enabled; };
  return k;
}

// A printed scene writes the seed used, so that a scene seeded from the clock prints as one that
// repeats the run (as run.json records it).
void declare_seed(Declare<WindSettings>& d) {
  const std::string expect = "an integer from 0 to 2147483647, or \"time\" (the millisecond clock)";
  Key<WindSettings>& k = with_wind(d.add(
      "seed", "integer or `\"time\"`", expect,
      "s of eq. (22). A number repeats a run exactly; `\"time\"` takes the millisecond clock when the scene is "
      "loaded, as the paper does. `run`, `compare` and `bench` print the seed used and `run.json` records it, so "
      "`--set wind.seed=N` repeats such a run"));
  k.read = [expect](const json& v, WindSettings& w, const KeyState&) -> std::optional<Refusal> {
    if (v.is_string() && v.get<std::string>() == "time") {
      w.seed = millisecond_clock_seed();
      w.seed_from_clock = true;
      return std::nullopt;
    }
    const std::optional<long long> n = as_integer(v);
    if (!n || *n < 0 || *n > INT_MAX) return Refusal{expect, ""};
    w.seed = static_cast<uint32_t>(*n);
    return std::nullopt;
  };
  k.write = [](const WindSettings& w) { return ordered_json(w.seed); };
}

// The first half of the wind: whether and how hard it blows.
void declare_wind_force(Declare<WindSettings>& d) {
  Key<WindSettings>& enabled = d.boolean("enabled", &WindSettings::enabled, "whether the wind blows at all");
  // A scene without a wind section has none (the struct's false); a section blows unless it says
  // otherwise.
  enabled.fill = [](WindSettings& w, const KeyState&) { w.enabled = true; };
  enabled.fallback = "`true`";
  with_wind(d.vec3("velocity", &WindSettings::velocity,
                   "v_hori of eq. (23), m/s: the steady wind at the reference height (the paper's Figure 9: "
                   "`[-18, 0, -0.5]`, `[-15, 0, -8]`, in its axes)"));
  with_wind(d.number("amplitude", &WindSettings::amplitude, non_negative(),
                     "A of eq. (22), m/s: the Perlin noise's amplitude (3.0 in the paper)"));
  with_wind(d.number("beta", &WindSettings::beta, non_negative(),
                     "β of eq. (26): the wind's strength on the water (1.5 in the paper's scenes)"));
  d.number("noise_scale", &WindSettings::noise_scale, positive(),
           "the spacing of the noise's lattice, m: the noise is N(x/ℓ)");
  declare_seed(d);
  d.choice("noise_redraw", &WindSettings::noise_redraw,
           {to_string(WindNoiseRedraw::step), to_string(WindNoiseRedraw::pulse), to_string(WindNoiseRedraw::never)},
           "when the noise is drawn anew (a new seed): every step (as the paper's clock seed does), every pulse, or "
           "never (one field, still sampled at the moving particles)");
}

}  // namespace

Section<WindSettings> wind_section() {
  Section<WindSettings> s{section_info("wind", "object", Need::optional, "an object (docs/scenes.md, \"wind\")",
                                       "none (no wind)", "the stochastic fluctuating wind field (paper section 3)"),
                          {}};
  Declare<WindSettings> d(s);
  declare_wind_force(d);
  d.number("air_density", &WindSettings::air_density, positive(), "ρ_air of eq. (26), kg/m³");
  d.number("reference_height", &WindSettings::reference_height, positive(), "h_ref of eqs. (23) and (25), m");
  d.number("roughness_length", &WindSettings::roughness_length, positive(), "z0 of eqs. (24) and (25), m");
  // The section reader sets the container's floor before the keys are read.
  Key<WindSettings>& bottom = d.number("bottom", &WindSettings::bottom, Rule{"a number", [](double) { return true; }},
                                       "z of the water's bottom, m: eq. (24) measures heights from it");
  bottom.fallback = "the container's floor (`container.min` z)";
  d.choice("acts_on", &WindSettings::acts_on, {to_string(WindTarget::all), to_string(WindTarget::surface)},
           "every fluid particle (the paper), or only free-surface ones: those with ρ/ρ0 below "
           "`surface_density_ratio` ([physics.md](physics.md#wind-section-3-algorithm-a3))");
  d.number("surface_density_ratio", &WindSettings::surface_density_ratio,
           Rule{"a number in (0, 1]", [](double x) { return x > 0.0 && x <= 1.0; }},
           "the free-surface test's threshold for `acts_on: surface`");
  finish(s, WindSettings{});
  return s;
}

// Two groups of keys, one for each form of the pulse windows of Figure 3.
Section<WindPulse> pulse_section() {
  Section<WindPulse> s{
      section_info("wind.pulse", "object", Need::optional,
                   "an object {\"period\": s, \"width\": s} or {\"a3_period\": n, \"a3_pulse_width\": steps}",
                   "none: the wind blows every step", "the pulse windows of Figure 3, in one of two forms"),
      {}};
  Declare<WindPulse> d(s);
  required(d.number("period", &WindPulse::period, positive(), "T, s: seconds form, with `width`")).group = "seconds";
  Key<WindPulse>& width = required(d.number("width", &WindPulse::width, positive(),
                                            "pw, s: the wind blows during the first pw seconds of every period; "
                                            "at most `period`"));
  width.group = "seconds";
  Declare<WindPulse>::at_most(width, "period", &WindPulse::width, &WindPulse::period, "wind.pulse.period",
                              ": a pulse cannot be longer than its period");
  required(d.integer("a3_period", &WindPulse::a3_period, 1, INT_MAX,
                     "an integer >= 1 (pulse widths in one period, Algorithm A3's period)",
                     "Algorithm A3's `period`: the period as a number of pulse widths; with `a3_pulse_width`"))
      .group = "steps";
  required(d.integer("a3_pulse_width", &WindPulse::a3_pulse_width, 1, INT_MAX,
                     "an integer >= 1 (steps of wind in each period, Algorithm A3's pulse_width)",
                     "Algorithm A3's `pulse_width`, in steps: the wind blows during the first `a3_pulse_width` steps "
                     "of every `a3_period` × `a3_pulse_width` steps"))
      .group = "steps";
  finish(s, WindPulse{});
  return s;
}

Section<RenderSettings> render_section() {
  Section<RenderSettings> s{
      section_info("render", "object", Need::optional,
                   "an object {\"camera\": {...}, \"fps\": number, \"speed_min\": number, \"speed_max\": number or "
                   "\"auto\", \"show_boundary\": true or false, \"style\": \"particles\" or \"water\"}",
                   "every key its default", "how `dfpbf run`'s frames look: camera, frame rate, colour range"),
      {}};
  Declare<RenderSettings> d(s);
  d.number("fps", &RenderSettings::fps, positive(),
           "frames per simulated second: frame k shows t = k / fps. `dfpbf run --fps` wins");
  d.number("speed_min", &RenderSettings::speed_min, non_negative(),
           "speed at the bottom of the colour map (blue), m/s");
  Key<RenderSettings>& top = d.add("speed_max", "number or `\"auto\"`", "\"auto\" or a number > render.speed_min",
                                   "speed at the top (red), m/s; `\"auto\"`: √(2 |g| H), the speed of a fall "
                                   "through the container's height H. `dfpbf run --speed-max` wins");
  top.read = [](const json& v, RenderSettings& r, const KeyState& st) -> std::optional<Refusal> {
    const bool lo = st.ok("speed_min");
    if (v.is_string() && v.get<std::string>() == "auto") {
      r.speed_max.reset();
    } else if (finite_number(v) && v.get<double>() > (lo ? r.speed_min : 0.0)) {
      r.speed_max = v.get<double>();
    } else {
      return Refusal{lo ? "\"auto\" or a number > render.speed_min (" + loader::fmt(r.speed_min) + ")"
                        : "\"auto\" or a number > render.speed_min",
                     ""};
    }
    return std::nullopt;
  };
  top.write = [](const RenderSettings& r) { return r.speed_max ? ordered_json(*r.speed_max) : ordered_json("auto"); };
  d.boolean("show_boundary", &RenderSettings::show_boundary,
            "draw the container's boundary particles (half-size spheres in one colour), as rigid bodies will be drawn");
  d.choice("style", &RenderSettings::style, {"particles", "water"},
           "how the fluid looks: `particles`, lit spheres coloured by speed, with the colour bar (for checking a "
           "simulation); `water`, a smoothed water surface that reflects the sky, refracts and absorbs by depth "
           "([rendering.md](rendering.md#the-water-style)). `dfpbf run --style` wins");
  d.boolean("water_speed_tint", &RenderSettings::water_speed_tint,
            "the water style's water coloured by speed through the particle style's colour map (`speed_min` to "
            "`speed_max`), with its colour bar, instead of the sea colour");
  d.choice("water_splat", &RenderSettings::water_splat, {"compute", "sprites"},
           "how the water style finds each pixel's nearest particle sphere and its thickness: `compute`, one compute "
           "pass over the particles; `sprites`, two passes of point sprites through the raster pipeline, which data-"
           "centre GPUs such as the H100 have little of. The images are the same "
           "([rendering.md](rendering.md#the-water-style))");
  d.integer("foam_max_particles", &RenderSettings::foam_max_particles, 0, 100000000,
            "an integer from 0 to 100000000",
            "the water style's cap on spray, foam and bubble particles, generated where the water traps air, breaks "
            "at a crest or moves fast ([rendering.md](rendering.md#foam-spray-and-bubbles)); 0: none");
  d.number("foam_lifetime", &RenderSettings::foam_lifetime, positive(),
           "seconds a spray, foam or bubble particle lives: between half of this and all of it");
  finish(s, RenderSettings{});
  return s;
}

Section<RenderCamera> camera_section() {
  Section<RenderCamera> s{
      section_info("render.camera", "object", Need::optional,
                   "an object {\"position\": [x, y, z], \"look_at\": [x, y, z], \"up\": [x, y, z], \"fov\": degrees}",
                   "absent: the default camera",
                   "the view; the default camera looks at the container's centre from the front, left and above, from "
                   "where the whole box fits the frame"),
      {}};
  Declare<RenderCamera> d(s);
  required(d.vec3("position", &RenderCamera::position, "the eye, m"));
  required(d.vec3("look_at", &RenderCamera::look_at, "the point at the frame's centre, m; not `position`"));
  d.vec3("up", &RenderCamera::up, "which way is up in the frame; not parallel to `look_at − position`");
  d.number("fov", &RenderCamera::fov_deg,
           Rule{"a vertical field of view in degrees, in (0, 180)", [](double x) { return x > 0.0 && x < 180.0; }},
           "vertical field of view, degrees");
  finish(s, RenderCamera{});
  return s;
}

}  // namespace dfpbf::keys
