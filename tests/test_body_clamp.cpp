// The body clamp (docs/physics.md step 4.7, cuda/physics/body_clamp.cuh): each body sample's
// normal, the push against brute force over a made-up layer, and whole steps in which fluid
// thrown at a body never ends inside it, on the engine and the reference alike.
#include "body_test_support.h"
#include "engine_test_support.h"
#include "reference_test_support.h"

#include "cuda/physics/body_clamp.cuh"
#include "engine/boundary_set.h"
#include "engine/cpu_backend.h"
#include "engine/rigid_bodies.h"
#include "reference/reference_solver.h"
#include "scene/body_sampling.h"
#include "scene/mesh_properties.h"

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include <cmath>
#include <random>

namespace dfpbf {
namespace {

nlohmann::json cube(double x, double y, double bottom, double side, bool dynamic) {
  return {{"name", "cube"}, {"mesh", "meshes/box.obj"}, {"position", {x, y, bottom}}, {"scale", side},
          {"dynamic", dynamic}, {"density", 500.0}};
}

// Each sample's offset to the surface: to its face of the cube, along the face's outward normal,
// as long as the layer's inset (the cube's inset is exact), for a static and a dynamic cube;
// none for the container's particles.
TEST(BodyClamp, EachSampleKnowsItsWayToItsFace) {
  for (const bool dynamic : {false, true}) {
    const Scene s =
        test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.025, cube(0.5, 0.5, 0.5, 0.2, dynamic)));
    const InitialState st = sample_scene(s);
    ASSERT_EQ(st.boundary_to_surface.size(), st.boundary_positions.size());
    const BodySample& b = st.bodies.at(0);
    const double d = body_layer_inset(s.particle_radius);
    for (std::size_t k = 0; k < b.first; ++k) ASSERT_EQ(glm::length(st.boundary_to_surface[k]), 0.0) << "container";
    for (std::size_t k = b.first; k < b.first + b.count; ++k) {
      const glm::dvec3 f = st.boundary_to_surface[k], x = st.boundary_positions[k];
      ASSERT_NEAR(glm::length(f), d, 1e-12);
      // Along a face normal of an axis-aligned cube, away from its centre.
      EXPECT_NEAR(std::abs(f.x) + std::abs(f.y) + std::abs(f.z), d, 1e-12);
      EXPECT_GT(glm::dot(x - glm::dvec3(0.5, 0.5, 0.6), f), 0.0);
      EXPECT_LT(distance_to_mesh(b.mesh, x + f), 1e-9) << "sample " << k << (dynamic ? " (dynamic)" : "");
    }
  }
}

// The push of body_clamp_push against brute force (a particle inside the nearest sample's face
// moves out along its normal to the margin, and loses its velocity into the face relative to
// the sample): random layers of samples of bodies 0-2, moving, with random offsets to their
// faces, and random fluid particles around them, moving.
TEST(BodyClamp, PushTakesAParticleInsideItsFaceOutToTheMargin) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float margin = 0.05f;
  int pushed = 0, approaching = 0, faces_other_than_nearest = 0;
  for (int round = 0; round < 400; ++round) {
    std::vector<Vec3> bx, bv, to_surface;
    std::vector<uint32_t> body;
    for (int k = 0; k < 12; ++k) {
      bx.push_back(Vec3{u(rng), u(rng), u(rng)});
      bv.push_back(Vec3{u(rng), u(rng), u(rng)});
      Vec3 f{u(rng), u(rng), u(rng)};
      f = ((0.3f + 0.1f * u(rng)) / std::sqrt(length_squared(f))) * f;
      to_surface.push_back(f);
      body.push_back(static_cast<uint32_t>(k % 3));
    }
    const Vec3 xi{u(rng), u(rng), u(rng)}, vi{u(rng), u(rng), u(rng)};
    std::vector<uint32_t> offsets{0, 12}, rows;
    for (uint32_t k = 0; k < 12; ++k) rows.push_back(11 - k);  // any order
    Neighbourhood nb{};
    nb.x = &xi;
    nb.boundary_x = bx.data();
    nb.boundary_v = bv.data();
    nb.boundary = NeighbourList{offsets.data(), rows.data()};
    const float reach = 0.5f;
    const BodyPush p = body_clamp_push(0, nb, to_surface.data(), body.data(), margin, reach, vi);
    // Brute force, in double: the nearest particle of a body other than the container, then of
    // its body's particles within `reach` more, not in front of its plane and with normals less
    // than about 95 degrees from its, the plane that leaves x_i furthest out.
    const auto dist = [&](int k) { return glm::length(glm::dvec3(xi.x - bx[k].x, xi.y - bx[k].y, xi.z - bx[k].z)); };
    const auto out = [&](int k) {
      const glm::dvec3 f(to_surface[k].x, to_surface[k].y, to_surface[k].z);
      return glm::dot(glm::dvec3(xi.x - bx[k].x, xi.y - bx[k].y, xi.z - bx[k].z), glm::normalize(f)) - glm::length(f);
    };
    int nearest = -1;
    for (int k = 0; k < 12; ++k)
      if (body[k] != 0 && (nearest < 0 || dist(k) < dist(nearest))) nearest = k;
    int face = nearest;
    for (int k = 0; k < 12; ++k) {
      if (k == nearest || body[k] != body[nearest] || dist(k) > dist(nearest) + reach) continue;
      const Vec3 d = bx[k] - bx[nearest];
      if (dot(d, to_surface[nearest]) > 0.0f) continue;
      const glm::dvec3 fk(to_surface[k].x, to_surface[k].y, to_surface[k].z);
      const glm::dvec3 fn(to_surface[nearest].x, to_surface[nearest].y, to_surface[nearest].z);
      if (glm::dot(glm::normalize(fk), glm::normalize(fn)) < -0.1) continue;
      if (out(k) > out(face)) face = k;
    }
    const float s = static_cast<float>(out(face));
    if (s >= margin) {  // the margin or more outside the face: left alone
      EXPECT_EQ(p.body, kNoBody);
      EXPECT_EQ(length_squared(p.dx), 0.0f);
      EXPECT_EQ(length_squared(p.dv), 0.0f);
      continue;
    }
    ++pushed;
    faces_other_than_nearest += face != nearest ? 1 : 0;
    const Vec3 n = (1.0f / std::sqrt(length_squared(to_surface[face]))) * to_surface[face];
    const float offset = std::sqrt(length_squared(to_surface[face]));
    EXPECT_EQ(p.body, body[nearest]);
    EXPECT_NEAR(dot(xi + p.dx - bx[face], n) - offset, margin, 1e-5f);
    EXPECT_NEAR(length_squared(p.dx - dot(p.dx, n) * n), 0.0f, 1e-10f) << "along n";
    // The velocity relative to the sample: its part into the face gone, the rest kept.
    const Vec3 before = vi - bv[face], after = vi + p.dv - bv[face];
    const float approach = dot(before, n);
    approaching += approach < 0.0f ? 1 : 0;
    EXPECT_NEAR(dot(after, n), std::max(approach, 0.0f), 1e-5f);
    EXPECT_NEAR(length_squared(after - dot(after, n) * n), length_squared(before - dot(before, n) * n), 1e-5f);
  }
  EXPECT_GT(faces_other_than_nearest, 10);
  EXPECT_GT(pushed, 50);
  EXPECT_GT(approaching, 20);
  EXPECT_LT(approaching, pushed - 20);
  EXPECT_LT(pushed, 350);
}

// On a sampled cube, edges and corners included: a centre outside the mesh by 0.3-1.2 r, where
// water stands, is never moved (the nearest sample there is often one of the other face's, whose
// plane runs through the water); a centre inside the mesh by up to 0.4 r always comes out of it.
// Positions random around the cube, the boundary rows by brute force over the support.
TEST(BodyClamp, KeepsTheWaterBesideACubesEdgesAndPushesOutWhatIsInside) {
  const double r = 0.025;
  const Scene s = test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.2, r, cube(0.5, 0.5, 0.5, 0.2, false)));
  const InitialState st = sample_scene(s);
  const BodySample& b = st.bodies.at(0);
  std::vector<Vec3> bx = test::to_vec3s(st.boundary_positions), to_surface = test::to_vec3s(st.boundary_to_surface);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.35, 0.85);
  const float margin = 0.05f * static_cast<float>(r);
  int outside = 0, inside = 0, moved_outside = 0, left_inside = 0;
  for (int trial = 0; trial < 60000 && (outside < 1500 || inside < 300); ++trial) {
    const glm::dvec3 p(u(rng), u(rng), u(rng));
    const double d = distance_to_mesh(b.mesh, p);
    const bool in = inside_mesh(b.mesh, p);
    const bool water = !in && d > 0.3 * r && d < 1.2 * r, shallow = in && d < 0.4 * r;
    if (!water && !shallow) continue;
    const Vec3 xi = test::to_vec3s({p})[0];
    std::vector<uint32_t> row;
    for (uint32_t k = 0; k < bx.size(); ++k)
      if (length_squared(xi - bx[k]) < 16.0f * static_cast<float>(r * r)) row.push_back(k);
    std::vector<uint32_t> offsets{0, static_cast<uint32_t>(row.size())};
    Neighbourhood nb{};
    nb.x = &xi;
    nb.boundary_x = bx.data();
    nb.boundary = NeighbourList{offsets.data(), row.data()};
    const BodyPush push =
        body_clamp_push(0, nb, to_surface.data(), st.boundary_bodies.data(), margin, static_cast<float>(r), Vec3{});
    if (water) {
      ++outside;
      moved_outside += push.body != kNoBody ? 1 : 0;
    } else {
      ++inside;
      const Vec3 moved = xi + push.dx;
      left_inside += inside_mesh(b.mesh, glm::dvec3(moved.x, moved.y, moved.z)) ? 1 : 0;
    }
  }
  std::printf("%d centres in the water beside the cube, %d moved; %d inside it, %d left inside\n", outside,
              moved_outside, inside, left_inside);
  ASSERT_GE(outside, 1500);
  ASSERT_GE(inside, 300);
  EXPECT_EQ(moved_outside, 0);
  EXPECT_EQ(left_inside, 0);
}

// Water thrown at a static cube at 3 m/s: no fluid centre ends a step inside the cube, on the
// engine and on the reference; without the clamp the same throw lets particles in (the test can
// fail), and the engine's fluid force on the cube stays the reference's.
struct ThrowResult {
  long inside = 0;
  double impulse_x = 0.0;  // the fluid's on the cube over the run, N s
};

nlohmann::json thrown_water(bool clamp, bool dynamic = false) {
  nlohmann::json j = test::pool_with_body(0.8, 0.6, 0.0, 0.03, cube(0.45, 0.3, 0.0, 0.2, dynamic));
  if (dynamic) j["bodies"][0]["density"] = 2000.0;  // it slides, and stays in the water's way
  j["container"] = {{"min", {0, 0, 0}}, {"max", {0.8, 0.6, 0.6}}};
  j["fluid_blocks"] =
      nlohmann::json::array({{{"min", {0.0, 0.15, 0.0}}, {"max", {0.24, 0.45, 0.3}}, {"velocity", {3.0, 0.0, 0.0}}}});
  j["boundary"]["clamp"] = clamp;
  return j;
}

long count_inside(const TriangleMesh& m, const std::vector<glm::dvec3>& x) {
  long n = 0;
  for (const glm::dvec3& p : x) n += inside_mesh(m, p) ? 1 : 0;
  return n;
}

// The CPU backend collecting the fluid's force on the (static) cube, as it does for dynamic bodies.
std::unique_ptr<CpuBackend> backend_with_forces(const Scene& s, const InitialState& st) {
  EngineConfig c = make_engine_config(s);
  c.collect_body_forces = true;
  return std::make_unique<CpuBackend>(
      c, FluidState{test::to_vec3s(st.fluid_positions), test::to_vec3s(st.fluid_velocities)},
      prepare_boundary(c, BoundaryInput{test::to_vec3s(st.boundary_positions), {}, st.boundary_bodies,
                                        test::to_vec3s(st.boundary_to_surface)}));
}

ThrowResult throw_on_engine(bool clamp, int steps, bool dynamic = false) {
  const Scene s = test::parse_in_scenes(thrown_water(clamp, dynamic));
  const InitialState st = sample_scene(s);
  Simulation sim(s, backend_with_forces(s, st));
  sim.attach_bodies(st);
  ThrowResult r;
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  for (int n = 0; n < steps; ++n) {
    sim.step();
    sim.backend().download(x, v, id);
    TriangleMesh posed = st.bodies[0].mesh;
    posed.vertices = sim.bodies()->vertices(0);
    r.inside += count_inside(posed, test::to_dvec3s(x));
    r.impulse_x += sim.body_forces().at(1).force[0] * s.time.dt;
  }
  return r;
}

TEST(BodyClamp, WaterThrownAtACubeNeverEndsAStepInsideIt) {
  const int steps = 40;
  const ThrowResult off = throw_on_engine(false, steps);
  EXPECT_GT(off.inside, 0) << "the throw is too gentle to test the clamp";
  const ThrowResult on = throw_on_engine(true, steps);
  EXPECT_EQ(on.inside, 0);
  std::printf("fluid particle samples inside the cube over %d steps: %ld without the clamp, %ld with it\n", steps,
              off.inside, on.inside);
}

// The same against a dynamic cube, which the water shoves along the floor: the clamp moves with
// it, and the cube takes the water's momentum (it moves towards +x).
TEST(BodyClamp, WaterThrownAtAMovingCubeNeverEndsAStepInsideIt) {
  const int steps = 40;
  const ThrowResult off = throw_on_engine(false, steps, true);
  EXPECT_GT(off.inside, 0) << "the throw is too gentle to test the clamp";
  const ThrowResult on = throw_on_engine(true, steps, true);
  EXPECT_EQ(on.inside, 0);
  EXPECT_GT(on.impulse_x, 0.0);
  std::printf("fluid particle samples inside the dynamic cube over %d steps: %ld without the clamp, %ld with it; "
              "the water's impulse on it %.4f N s\n",
              steps, off.inside, on.inside, on.impulse_x);
}

TEST(BodyClamp, ReferenceKeepsTheThrownWaterOutAndAgreesOnTheForce) {
  const Scene s = test::parse_in_scenes(thrown_water(true));
  const InitialState st = sample_scene(s);
  reference::ReferenceSolver ref(s, st);
  Simulation sim(s, backend_with_forces(s, st));
  sim.attach_bodies(st);
  double ref_px = 0.0, engine_px = 0.0;
  long inside = 0;
  for (int n = 0; n < 25; ++n) {
    ref.step();
    sim.step();
    inside += count_inside(st.bodies[0].mesh, ref.positions());
    ref_px += ref.body_force(1).x * s.time.dt;
    engine_px += sim.body_forces().at(1).force[0] * s.time.dt;
  }
  EXPECT_EQ(inside, 0);
  EXPECT_GT(ref_px, 0.0) << "the water did not reach the cube";
  EXPECT_NEAR(engine_px, ref_px, 0.1 * ref_px) << "engine " << engine_px << " N s, reference " << ref_px << " N s";
}

}  // namespace
}  // namespace dfpbf
