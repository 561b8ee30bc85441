// Two-way coupling, measured against physics (issue 17): Archimedes for a floating, a sinking and
// a neutrally buoyant cube, and the momentum a body gives the fluid it pushes into.
#include "body_test_support.h"
#include "cuda_test_support.h"
#include "engine_test_support.h"

#include "engine/rigid_bodies.h"
#include "scene/mesh_properties.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace dfpbf {
namespace {

constexpr double kSide = 0.3;  // the cube, m
constexpr double kR = 0.03;    // particle radius: the cube is 5 lattice spacings on a side

// The cube's faces half a lattice spacing off the fluid lattice's planes (x, y and z of the
// lattice are 2r (k + 1)), so that the fluid around it starts one spacing from its layer, as a
// resting fluid stands; bottom_z must be 2r k + r as well. kSide and kPool are whole numbers of
// spacings at every radius the tests use (0.03 down to 0.005).
constexpr double kPool = 0.9;
constexpr double kCubeCentreXY = 0.42;  // faces at 0.27 and 0.57 at r = 0.03

// v moved to the nearest 2r k + r: half a lattice spacing off the fluid lattice's planes.
double half_off_lattice(double v, double r) { return 2.0 * r * std::round((v - r) / (2.0 * r)) + r; }

nlohmann::json cube(double density, double bottom_z, int seed = 1, double r = kR) {
  const double centre = half_off_lattice(kCubeCentreXY - 0.5 * kSide, r) + 0.5 * kSide;
  return {{"name", "cube"}, {"mesh", "meshes/box.obj"}, {"position", {centre, centre, half_off_lattice(bottom_z, r)}},
          {"scale", kSide}, {"dynamic", true}, {"density", density}, {"seed", seed}};
}

// The water's free surface away from the cube: over columns 2r wide centred on the fluid
// lattice's lines (x, y = 2r (k + 1)), more than the cube's half-diagonal and 2r from its axis and
// a column from the walls, the mean of the top particle's z + r. (A level from the water's volume
// over the area around the cube, as this test first took, counts whole columns against a
// continuous area: with 14 columns across the pool it came out 0.016-0.056 m above the surface
// the particles show, and the share under it 0.566 where under the surface it is 0.39.)
double water_level(const std::vector<glm::dvec3>& x, const glm::dvec3& centre, double r) {
  const double s = 2.0 * r;
  const int n = static_cast<int>(std::lround(kPool / s));
  std::vector<double> top(static_cast<std::size_t>(n * n), -1.0);
  for (const glm::dvec3& p : x) {
    const int i = std::clamp(static_cast<int>(std::lround(p.x / s)) - 1, 0, n - 1);
    const int j = std::clamp(static_cast<int>(std::lround(p.y / s)) - 1, 0, n - 1);
    top[static_cast<std::size_t>(i * n + j)] = std::max(top[static_cast<std::size_t>(i * n + j)], p.z + r);
  }
  const double away = 0.5 * kSide * std::sqrt(3.0) + s;
  double sum = 0.0;
  int count = 0;
  for (int i = 1; i < n - 2; ++i)
    for (int j = 1; j < n - 2; ++j) {
      const double cx = s * (i + 1), cy = s * (j + 1), t = top[static_cast<std::size_t>(i * n + j)];
      if (t < 0.0 || std::hypot(cx - centre.x, cy - centre.y) < away) continue;
      sum += t;
      ++count;
    }
  return count > 0 ? sum / count : 0.0;
}

// The share of the cube's volume below z = level, from 16^3 points of its interior at its pose.
double submerged_share(const RigidBodies& bodies, double level) {
  const MeshBounds rest = mesh_bounds(bodies.sample(0).mesh);
  const int n = 16;
  int below = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const glm::dvec3 f((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n);
        const glm::dvec3 p = bodies.placed(0, rest.min + f * (rest.max - rest.min));
        below += p.z < level ? 1 : 0;
      }
  return static_cast<double>(below) / (n * n * n);
}

struct Settled {
  double mean_share = 0.0;    // of the cube's volume under water, over the last second
  double mean_bottom = 0.0;   // of the cube's mesh, over the last second
  double mean_force_z = 0.0;  // the fluid's vertical force, over the last second
  double lowest_bottom = 1e9; // over the whole run
  double weight = 0.0;        // M g
  double speed = 0.0;         // at the end
  glm::dvec3 roll_pitch_yaw{0.0};
};

// The pool with the cube held still for `settle` seconds (a static body), so that the water around
// it is at rest, then the cube let go (dynamic) from that state, the body clamp (docs/physics.md,
// step 4.7) on throughout. (The clamp's first form gave a pushed particle the velocity of its
// push: the water settled against it, and the cube let go sank 0.18 m before the water caught
// up, so the cube was held without the clamp; today's clamp only stops a particle's approach.)
// A backend of the kind named: "cpu" or "cuda".
std::unique_ptr<Backend> backend_of(const std::string& kind, const Scene& s, const InitialState& st) {
  if (kind == "cuda") return test::make_gpu(s, st);
  return test::make_cpu_backend(s, st);
}

Simulation released_cube(const Scene& s, double settle, const std::string& backend) {
  InitialState st = sample_scene(s);
  if (settle > 0.0) {
    Scene held = s;
    held.bodies[0].dynamic = false;
    InitialState held_state = sample_scene(held);
    Simulation pre(held, backend_of(backend, held, held_state));
    pre.attach_bodies(held_state);
    for (long n = 0; n < std::lround(settle / s.time.dt); ++n) pre.step();
    std::vector<Vec3> x, v;
    std::vector<uint32_t> id;
    pre.backend().download(x, v, id);
    for (std::size_t k = 0; k < id.size(); ++k) {
      st.fluid_positions[id[k]] = glm::dvec3(x[k].x, x[k].y, x[k].z);
      st.fluid_velocities[id[k]] = glm::dvec3(v[k].x, v[k].y, v[k].z);
    }
  }
  Simulation sim(s, backend_of(backend, s, st));
  sim.attach_bodies(st);
  return sim;
}

Settled run_cube(double density, double start_bottom, double depth, double height, double seconds,
                 double settle = 0.0, int seed = 1, double r = kR, const std::string& backend = "cpu") {
  const Scene s =
      test::parse_in_scenes(test::pool_with_body(kPool, height, depth, r, cube(density, start_bottom, seed, r)));
  Simulation sim = released_cube(s, settle, backend);
  const RigidBodies& bodies = *sim.bodies();
  const long steps = static_cast<long>(std::lround(seconds / s.time.dt));
  const long from = steps - static_cast<long>(std::lround(1.0 / s.time.dt));
  Settled out;
  out.weight = bodies.sample(0).mass * 9.81;
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  for (long n = 1; n <= steps; ++n) {
    sim.step();
    double bottom = 1e9;
    for (const glm::dvec3& p : bodies.vertices(0)) bottom = std::min(bottom, p.z);
    out.lowest_bottom = std::min(out.lowest_bottom, bottom);
    if (n <= from) continue;
    sim.backend().download(x, v, id);
    out.mean_bottom += bottom;
    out.mean_share += submerged_share(bodies, water_level(test::to_dvec3s(x), bodies.state(0).centre, r));
    out.mean_force_z += sim.body_forces().at(1).force[2];
  }
  const double k = static_cast<double>(steps - from);
  out.mean_share /= k, out.mean_bottom /= k, out.mean_force_z /= k;
  out.speed = glm::length(bodies.state(0).velocity);
  out.roll_pitch_yaw = roll_pitch_yaw_degrees(bodies.state(0).orientation);
  std::printf("r = %g, %zu fluid particles: cube of %g kg/m^3 over the last second: %.4f of its volume under "
              "water, bottom at %.4f m (start %.4f, lowest %.4f), fluid force %.4f of its weight, speed %.4f m/s at "
              "the end\n",
              r, x.size(), density, out.mean_share, out.mean_bottom, start_bottom, out.lowest_bottom,
              out.mean_force_z / out.weight, out.speed);
  return out;
}

// Half its density: half its volume under water. (Archimedes fixes the volume; a cube of specific
// gravity 0.5 is unstable face down, its metacentre below its centre of mass, and rolls towards
// floating on an edge, so its draft is not half its height.) Issue 17 asks for 5 %: not at this
// resolution. The error shrinks with r (the next tests): 9.3, 5.8 and 5.3 % at 20, 30 and 40 r
// a side on the CPU; the GPU test below asks for 5 % at 60 r. Measured here (the cube 10 r on a
// side, the layer 0.65 r inside the mesh), under the free surface the particles show:
// 0.409-0.422 for sampling seeds 1-4, 0.415 on average, the fluid carrying the cube's weight
// within 0.5 %. The cause (bench/RESULTS.md, "Issue 17, third part"): a wet face takes about
// rho g (d + e) with e = 0.7-0.9 r over the hydrostatic pressure at its depth d below that
// surface, on a fully wet body the top face's e cancels the bottom's (a cube held under water
// takes 0.98-1.02 rho g V), a floating body keeps e's lift, rho g A e. The inset that makes the
// submerged force right is what makes e so large (at an inset of r, e is about zero and the
// submerged force 15 % short). So the test holds the four seeds' mean to the measured 0.415
// within its seed-to-seed spread and a margin: 0.37-0.55, which fails on a cube that sinks,
// rides on the surface or rolls to a pose of another volume.
TEST(BodyCoupling, ACubeOfHalfTheWatersDensityFloatsHalfUnderWater) {
  const double depth = 0.45;
  double share = 0.0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Settled r = run_cube(500.0, 0.33, depth, 0.9, 3.0, 0.0, seed);
    EXPECT_NEAR(r.mean_force_z, r.weight, 0.05 * r.weight);
    share += r.mean_share / seeds;
  }
  std::printf("mean share under water over %d sampling seeds: %.4f\n", seeds, share);
  EXPECT_GT(share, 0.37);
  EXPECT_LT(share, 0.55);
}

// The floating cube's error is one of resolution: its share under water moves towards half as the
// radius shrinks, the gap about halving with r from 10 r to 20 r a side (first order in r over the
// cube's side, as a constant excess depth e of 0.7-0.9 r on the wet face predicts, above), more
// slowly beyond. Measured (seed 1, CPU, 3 s): 0.419 at r = 0.03 (10 r a side), 0.454 at
// r = 0.015 (20 r), a gap of 0.57 times the first; 0.471 at r = 0.01 (30 r), 0.474 at
// r = 0.0075 (40 r).
// The test asks for at most 0.7 times and no overshoot past half by more than 5 %.
TEST(BodyCoupling, TheFloatingCubesErrorShrinksWithTheRadius) {
  const Settled coarse = run_cube(500.0, 0.33, 0.45, 0.9, 3.0, 0.0, 1, 0.03);
  const Settled fine = run_cube(500.0, 0.33, 0.45, 0.9, 3.0, 0.0, 1, 0.015);
  const double gap_coarse = std::abs(coarse.mean_share - 0.5), gap_fine = std::abs(fine.mean_share - 0.5);
  std::printf("share %.4f at r = 0.03, %.4f at r = 0.015: the gap to half %.3f times the first\n",
              coarse.mean_share, fine.mean_share, gap_fine / gap_coarse);
  EXPECT_LT(gap_fine, 0.7 * gap_coarse);
  EXPECT_LT(fine.mean_share, 0.525);
  EXPECT_NEAR(fine.mean_force_z, fine.weight, 0.05 * fine.weight);
}

// Issue 17's 5 % on the GPU, where the resolution it needs is cheap: r = 0.005, the cube 60 r on a
// side (364k particles). On the CPU the gap to half fell from 16.2 % at 10 r a side to 9.3, 5.8
// and 5.3 % at 20, 30 and 40 r (seed 1, 3 s); here 5 s, the mean over the last second, two
// sampling seeds, each held to 5 %.
TEST(Cuda, ABodyCubeOfHalfTheWatersDensityFloatsWithinFivePercentOfHalfAtSixtyRadiiASide) {
  REQUIRE_GPU();
  for (int seed = 1; seed <= 2; ++seed) {
    const Settled s = run_cube(500.0, 0.33, 0.45, 0.9, 5.0, 0.0, seed, 0.005, "cuda");
    EXPECT_NEAR(s.mean_share, 0.5, 0.05 * 0.5) << "seed " << seed;
    EXPECT_NEAR(s.mean_force_z, s.weight, 0.05 * s.weight) << "seed " << seed;
  }
}

// The radii of DFPBF_ARCHIMEDES_RADII (comma-separated); each must divide 0.15 m, so that the cube
// and the pool are whole spacings. An entry that is not a positive number is reported in *bad.
std::vector<double> archimedes_radii(std::string* bad) {
  std::vector<double> radii;
  const char* asked = std::getenv("DFPBF_ARCHIMEDES_RADII");
  const std::string list = asked ? asked : "";
  for (std::size_t at = 0; at < list.size();) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const std::string item = list.substr(at, comma - at);
    char* end = nullptr;
    const double r = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(r > 0.0)) {
      *bad = "DFPBF_ARCHIMEDES_RADII: expected positive radii in metres separated by commas, got '" + item + "'";
      return {};
    }
    radii.push_back(r);
    at = comma + 1;
  }
  return radii;
}

// The floating cube at the radii DFPBF_ARCHIMEDES_RADII names (e.g. "0.01,0.0075") on the backend
// DFPBF_ARCHIMEDES_BACKEND names (cpu, the default, or cuda), one sampling seed each: how its share
// under water moves with resolution (bench/RESULTS.md, "Issue 17, the floating cube against
// resolution"). Skipped when no radius is set: at r = 0.0075 it is 90k particles, many minutes a
// radius on two cores.
TEST(BodyCoupling, FloatingCubeAtTheRadiiAsked) {
  std::string bad;
  const std::vector<double> radii = archimedes_radii(&bad);
  ASSERT_TRUE(bad.empty()) << bad;
  if (radii.empty()) GTEST_SKIP() << "set DFPBF_ARCHIMEDES_RADII to measure";
  const char* b = std::getenv("DFPBF_ARCHIMEDES_BACKEND");
  const std::string backend = b && *b ? b : "cpu";
  ASSERT_TRUE(backend == "cpu" || backend == "cuda")
      << "DFPBF_ARCHIMEDES_BACKEND: expected cpu or cuda, got '" << backend << "'";
  if (backend == "cuda") REQUIRE_GPU();
  for (double r : radii) {
    const double spacings = 0.5 * kSide / r;  // the cube's side in spacings of 2r
    ASSERT_NEAR(spacings, std::round(spacings), 1e-9) << "r = " << r << " does not divide 0.15 m into whole spacings";
    const Settled s = run_cube(500.0, 0.33, 0.45, 0.9, 3.0, 0.0, 1, r, backend);
    std::printf("%s, r = %g: the cube %g r on a side, share %.4f, %.1f %% from half\n", backend.c_str(), r, kSide / r,
                s.mean_share, 100.0 * std::abs(s.mean_share - 0.5) / 0.5);
    EXPECT_NEAR(s.mean_force_z, s.weight, 0.05 * s.weight);
  }
}

// Twice the water's density: it sinks and rests on the floor, inside the box.
TEST(BodyCoupling, ACubeOfTwiceTheWatersDensitySinksToTheFloor) {
  const Settled r = run_cube(2000.0, 0.15, 0.45, 0.9, 2.0);
  EXPECT_GE(r.lowest_bottom, -1e-9) << "the cube passed the floor";
  EXPECT_LT(r.mean_bottom, 0.5 * kR) << "it does not rest on the floor";
  EXPECT_LT(r.speed, 0.05);
}

// The water's density, let go in water at rest (held still for 0.5 s first: let go in water that
// starts from the lattice it first sinks, as the water's pressure takes a few steps to build while
// the cube's weight acts from the first). Issue 17 asks that it stay suspended. Measured with the
// layer 0.65 r inside the mesh and the body clamp on it: the fluid carries 1.007 of its weight over
// the last second, its bottom 0.229 m on average there (let go at 0.21 m, never below 0.203 m;
// with the layer r inside the mesh it sank to the floor's fluid layer in about 1.2 s).
TEST(BodyCoupling, ACubeOfTheWatersDensityStaysSuspended) {
  const double start = 0.21;
  const Settled r = run_cube(1000.0, start, 0.66, 0.9, 2.0, 0.5);
  EXPECT_NEAR(r.mean_force_z, r.weight, 0.05 * r.weight);
  EXPECT_NEAR(r.mean_bottom, start, 0.15 * kSide) << "it sank or rose";
  EXPECT_GT(r.lowest_bottom, 0.5 * kSide) << "it reached the floor";
}

// Gravity off, a cube moving into a free blob of resting water: what the cube loses the water
// gains. The force on the cube lags one step (docs/physics.md): the comparison leaves the last
// step's force out of the cube's side.
TEST(BodyCoupling, ABodyPushedIntoRestingFluidGivesItTheMomentumItLoses) {
  // The box is large enough that the water does not reach its far wall in the 60 steps (the walls'
  // share would leave the balance).
  nlohmann::json j = test::pool_with_body(1.6, 1.2, 0.1, kR, cube(1000.0, 0.4));
  j["gravity"] = {0, 0, 0};
  j["fluid_blocks"] = nlohmann::json::array({{{"min", {0.45, 0.25, 0.25}}, {"max", {1.05, 0.95, 0.95}}}});
  j["bodies"][0]["position"] = {0.2, 0.6, 0.45};
  j["bodies"][0]["velocity"] = {1.0, 0.0, 0.0};
  const Scene s = test::parse_in_scenes(j);
  Simulation sim = test::make_simulation(s);
  const RigidBodies& bodies = *sim.bodies();
  const double mass = bodies.sample(0).mass, m = s.rest_density * std::pow(2.0 * kR, 3);
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  double last_force_x = 0.0;
  for (int n = 0; n < 60; ++n) {
    sim.step();
    last_force_x = sim.body_forces().at(1).force[0];
  }
  sim.backend().download(x, v, id);
  double fluid_px = 0.0;
  for (const Vec3& u : v) fluid_px += m * u.x;
  const double body_lost = mass * (1.0 - bodies.state(0).velocity.x) - last_force_x * s.time.dt;
  std::printf("the cube lost %.4f N s (%.3f of its momentum), the fluid gained %.4f N s\n", body_lost,
              body_lost / mass, fluid_px);
  EXPECT_GT(body_lost, 0.05 * mass) << "the cube hardly slowed down: it did not reach the water";
  EXPECT_LT(bodies.state(0).velocity.x, 1.0);
  EXPECT_NEAR(fluid_px, body_lost, 0.1 * body_lost) << "the fluid gained " << fluid_px << " N s, the cube lost " << body_lost;
}

}  // namespace
}  // namespace dfpbf
