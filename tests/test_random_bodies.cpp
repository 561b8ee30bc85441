// Bodies nobody tuned for (issue 17): a random pool with one random body, a box or a lifebuoy,
// static or dynamic, of any density, scale, rotation and place (in the water, half in it, above
// it), dropped or thrown at up to 2 m/s. Over 120 steps no fluid centre is ever inside the body
// (every fifth step), the body stays inside the container, and nothing runs away (no fluid
// particle faster than a fall from the box's height with a generous margin allows). The body
// clamp measures each centre against the mesh itself (docs/physics.md step 4.7). (The clamp
// before it stood a sample's face plane for the surface, and on a lifebuoy scaled so that its
// tube is 2 r across a centre ended a step a hair inside, 6e-5 m, once in the eight scenes of
// seeds 1-8: this test allowed 0.05 r then.) Eight scenes by default; DFPBF_RANDOM_BODIES=N runs
// N.
#include "body_test_support.h"
#include "engine_test_support.h"
#include "random_scene.h"

#include "engine/rigid_bodies.h"
#include "scene/mesh_properties.h"

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace dfpbf {
namespace {

struct RandomBodyScene {
  nlohmann::json json;
  std::string what;
};

RandomBodyScene random_body_scene(unsigned seed) {
  test::SceneDice d(seed);
  const double r = d.uniform(0.03, 0.045);
  const double sx = d.uniform(0.7, 1.2), sy = d.uniform(0.7, 1.2), sz = d.uniform(0.7, 1.0);
  const double depth = d.uniform(0.25, 0.5) * sz;
  const bool lifebuoy = d.chance(0.4);
  const bool dynamic = d.chance(0.75);
  // The box's side or the lifebuoy's scale: thick enough for the layer's inset (2 * 0.65 r).
  // The reach from the mesh's origin (the torus's centre, the box's bottom face's) any rotation
  // keeps the mesh within, and the scale kept to what fits the box with 0.03 m to spare.
  const double reach_per_scale = lifebuoy ? std::hypot(0.32, 0.07) : std::sqrt(0.5 * 0.5 + 0.5 * 0.5 + 1.0);
  const double fits = (std::min({sx, sy, sz}) - 0.06) / (2.0 * reach_per_scale);
  const double scale = std::min(fits, lifebuoy ? d.uniform(0.8, 1.2) : d.uniform(0.15, 0.35));
  const double half = reach_per_scale * scale;
  const double x = d.uniform(half + 0.03, sx - half - 0.03), y = d.uniform(half + 0.03, sy - half - 0.03);
  const double z = d.uniform(half + 0.03, sz - half - 0.03);
  const double density = d.uniform(300.0, 2500.0);
  const glm::dvec3 rot(d.uniform(-40.0, 40.0), d.uniform(-40.0, 40.0), d.uniform(0.0, 90.0));
  const glm::dvec3 vel = d.chance(0.5) ? glm::dvec3(d.uniform(-2, 2), d.uniform(-2, 2), d.uniform(-2, 0.5)) : glm::dvec3(0.0);
  nlohmann::json body = {{"name", lifebuoy ? "lifebuoy" : "box"},
                         {"mesh", lifebuoy ? "meshes/lifebuoy.obj" : "meshes/box.obj"},
                         {"position", {x, y, z}},
                         {"rotation", {rot.x, rot.y, rot.z}},
                         {"scale", scale},
                         {"dynamic", dynamic},
                         {"density", density},
                         {"seed", static_cast<int>(seed)}};
  if (dynamic) body["velocity"] = {vel.x, vel.y, vel.z};
  nlohmann::json j = test::pool_with_body(1.0, sz, depth, r, body);
  j["container"] = {{"min", {0, 0, 0}}, {"max", {sx, sy, sz}}};
  j["fluid_blocks"] = nlohmann::json::array({{{"min", {0, 0, 0}}, {"max", {sx, sy, depth}}}});
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "seed %u: r %.4f, box %.3f x %.3f x %.3f, water %.3f deep; %s %s, scale %.3f, at (%.3f %.3f %.3f), "
                "rotated (%.0f %.0f %.0f) deg, %.0f kg/m^3, v (%.2f %.2f %.2f)",
                seed, r, sx, sy, sz, depth, dynamic ? "dynamic" : "static", lifebuoy ? "lifebuoy" : "box", scale, x, y,
                z, rot.x, rot.y, rot.z, density, vel.x, vel.y, vel.z);
  return {j, buf};
}

TEST(RandomBodies, NoFluidInsideAndTheBodyStaysInTheBox) {
  const char* asked = std::getenv("DFPBF_RANDOM_BODIES");
  char* end = nullptr;
  const long wanted = asked && *asked ? std::strtol(asked, &end, 10) : 8;
  ASSERT_TRUE(!asked || !*asked || (*end == '\0' && wanted >= 1 && wanted <= 1000))
      << "DFPBF_RANDOM_BODIES=" << asked << ": expected a whole number of scenes, 1 to 1000";
  const int scenes = static_cast<int>(wanted), steps = 120;
  int ran = 0;
  for (unsigned seed = 1; ran < scenes && seed < static_cast<unsigned>(5 * scenes + 40); ++seed) {
    const RandomBodyScene rs = random_body_scene(seed);
    Scene s;
    try {
      s = test::parse_in_scenes(rs.json);
    } catch (const std::exception& e) {
      // A draw the scene's own checks refuse (the body outside the box): a clear refusal is
      // what a user gets; draw again.
      std::printf("%s: refused (%s)\n", rs.what.c_str(), e.what());
      continue;
    }
    ++ran;
    SCOPED_TRACE(rs.what);
    Simulation sim = test::make_simulation(s);
    const RigidBodies& bodies = *sim.bodies();
    const glm::dvec3 lo = s.container.min, hi = s.container.max;
    const double fastest = 3.0 * std::sqrt(2.0 * 9.81 * (hi.z - lo.z)) + 4.0;
    std::vector<Vec3> x, v;
    std::vector<uint32_t> id;
    long inside = 0;
    double top_speed = 0.0, worst_out = 0.0, deepest = 0.0;
    for (int n = 1; n <= steps; ++n) {
      sim.step();
      for (const glm::dvec3& p : bodies.vertices(0))
        for (int a = 0; a < 3; ++a) worst_out = std::max({worst_out, lo[a] - p[a], p[a] - hi[a]});
      if (n % 5 != 0) continue;
      sim.backend().download(x, v, id);
      TriangleMesh m = bodies.sample(0).mesh;
      m.vertices = bodies.vertices(0);
      const MeshBounds b = mesh_bounds(m);
      for (std::size_t i = 0; i < x.size(); ++i) {
        top_speed = std::max(top_speed, static_cast<double>(std::sqrt(length_squared(v[i]))));
        const glm::dvec3 p(x[i].x, x[i].y, x[i].z);
        if (p.x < b.min.x || p.y < b.min.y || p.z < b.min.z || p.x > b.max.x || p.y > b.max.y || p.z > b.max.z) continue;
        if (inside_mesh(m, p)) {
          const double depth = distance_to_mesh(m, p);
          if (inside < 3) ADD_FAILURE() << "step " << n << ": fluid particle " << id[i] << " " << depth << " m inside";
          deepest = std::max(deepest, depth);
          ++inside;
        }
      }
    }
    std::printf("%s: %zu fluid particles; %ld samples inside the body (deepest %.2g r), fastest %.2f m/s, body out "
                "of the box by %.4f m\n",
                rs.what.c_str(), x.size(), inside, deepest / s.particle_radius, top_speed, worst_out);
    EXPECT_EQ(inside, 0);
    EXPECT_LT(worst_out, 0.25 * s.particle_radius) << "the body left the container";
    EXPECT_LT(top_speed, fastest) << "the fluid ran away";
  }
  EXPECT_EQ(ran, scenes) << "too many draws refused";
}

}  // namespace
}  // namespace dfpbf
