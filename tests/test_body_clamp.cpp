// The body clamp (docs/physics.md step 4.7, cuda/physics/body_clamp.cuh): the signed distance to
// each shipped mesh and the push against brute force, the water beside the meshes left alone and
// what is inside pushed out, and whole steps in which fluid thrown at a body never ends inside
// it, on the engine and the reference alike.
#include "body_test_support.h"
#include "engine_test_support.h"
#include "reference_test_support.h"

#include "cuda/physics/body_clamp.cuh"
#include "engine/backend_factory.h"
#include "engine/body_surface_builder.h"
#include "engine/boundary_set.h"
#include "engine/cpu_backend.h"
#include "engine/rigid_bodies.h"
#include "reference/reference_solver.h"
#include "scene/body_sampling.h"
#include "scene/mesh_properties.h"

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace dfpbf {
namespace {

nlohmann::json cube(double x, double y, double bottom, double side, bool dynamic) {
  return {{"name", "cube"}, {"mesh", "meshes/box.obj"}, {"position", {x, y, bottom}}, {"scale", side},
          {"dynamic", dynamic}, {"density", 500.0}};
}

// A body of the scene with its placed mesh, and the body clamp's surfaces of it (band 2r).
struct SurfaceCase {
  std::string name;
  InitialState state;
  BodySurfaces surfaces;
  double r = 0.0;
};

SurfaceCase surface_case(const nlohmann::json& body, double r, double pool) {
  const Scene s = test::parse_in_scenes(test::pool_with_body(pool, pool, 0.2, r, body));
  SurfaceCase c{body.value("mesh", std::string("?")), sample_scene(s), {}, r};
  c.surfaces = build_body_surfaces({BodyMesh{1, &c.state.bodies.at(0).mesh}}, static_cast<float>(2.0 * r));
  return c;
}

nlohmann::json shipped_body(const char* mesh, double scale, double x, double y, double z, double yaw) {
  return {{"name", "body"}, {"mesh", mesh}, {"position", {x, y, z}}, {"scale", scale},
          {"rotation", {0.0, 0.0, yaw}}, {"dynamic", false}, {"density", 500.0}};
}

std::vector<SurfaceCase> shipped_cases() {
  std::vector<SurfaceCase> out;
  out.push_back(surface_case(cube(0.5, 0.5, 0.5, 0.2, false), 0.025, 1.0));
  out.push_back(surface_case(shipped_body("meshes/lifebuoy.obj", 1.0, 0.6, 0.6, 0.4, 0.0), 0.019, 1.2));
  out.push_back(surface_case(shipped_body("meshes/lighthouse.obj", 0.6, 1.0, 1.0, 0.0, 0.0), 0.019, 2.0));
  out.push_back(surface_case(shipped_body("meshes/boat_hull.obj", 1.0, 1.0, 1.0, 0.5, 20.0), 0.025, 2.0));
  return out;
}

// The signed distance of surface_distance.cuh against brute force in double (the nearest point
// over every triangle, the side by the winding number): random points around each shipped mesh,
// half of them within 0.3 r of its surface, where the side matters.
TEST(BodyClamp, SignedDistanceToEachShippedMeshMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const SurfaceCase& c : shipped_cases()) {
    const TriangleMesh& m = c.state.bodies.at(0).mesh;
    const MeshBounds box = mesh_bounds(m);
    const double band = 2.0 * c.r;
    int near = 0, inside = 0, checked = 0;
    for (int trial = 0; trial < 200000 && checked < 4000; ++trial) {
      glm::dvec3 p;
      for (int a = 0; a < 3; ++a) p[a] = box.min[a] - 2.5 * band + u(rng) * (box.max[a] - box.min[a] + 5.0 * band);
      const double d = distance_to_mesh(m, p);
      if (d > 3.0 * band || (checked % 2 == 0 && d > 0.3 * c.r)) continue;
      ++checked;
      const Vec3 pf = test::to_vec3s({p})[0];
      const glm::dvec3 pd(pf.x, pf.y, pf.z);  // the point as the engine sees it
      const double dd = distance_to_mesh(m, pd);
      const SurfacePoint sp = nearest_surface_point(c.surfaces.view(), 0, pf);
      if (dd > 1.001 * band) {
        EXPECT_FALSE(sp.found) << c.name << " at " << dd << " m from the surface";
        continue;
      }
      if (dd < 0.999 * band) {
        ASSERT_TRUE(sp.found) << c.name << " at " << dd << " m from the surface";
      }
      if (!sp.found) continue;
      ++near;
      // To float rounding (about 1e-7 m at these coordinates, more on the lighthouse's slivers).
      EXPECT_NEAR(std::abs(sp.distance), dd, 1e-5) << c.name;
      const glm::dvec3 q(sp.closest.x, sp.closest.y, sp.closest.z);
      EXPECT_NEAR(glm::length(pd - q), dd, 1e-5) << c.name;
      EXPECT_NEAR(length(sp.outward), 1.0f, 1e-5f);
      if (dd < 1e-5) continue;  // on the surface to rounding: either side
      const bool in = inside_mesh(m, pd);
      inside += in ? 1 : 0;
      EXPECT_EQ(sp.distance < 0.0f, in) << c.name << ": a point " << dd << " m from the surface";
      // Outward: from q away from the body (a short way: in a sharp concave corner a longer one
      // meets the other face).
      const glm::dvec3 n(sp.outward.x, sp.outward.y, sp.outward.z);
      EXPECT_FALSE(inside_mesh(m, q + 0.01 * c.r * n)) << c.name << ": a point " << dd << " m from the surface"
          << " p " << pd.x << " " << pd.y << " " << pd.z << " q " << q.x << " " << q.y << " " << q.z << " n " << n.x << " " << n.y << " " << n.z << " in " << in << " w(q+) " << winding_number(m, q + 0.01 * c.r * n);
    }
    std::printf("%s: %zu triangles, %zu in the grid's lists; %d points checked, %d within the band, %d of them inside\n",
                c.name.c_str(), c.surfaces.triangles.size(), c.surfaces.cell_triangles.size(), checked, near, inside);
    EXPECT_GE(checked, 4000) << c.name;
    EXPECT_GT(inside, 300) << c.name;
  }
}

// The push of body_clamp_push against brute force on a moving lifebuoy (random poses, velocities
// and spins): a centre inside or less than the margin outside moves to the margin outside the
// posed mesh, along the surface's normal there, and loses only its approach to the surface
// relative to the body at that point; one further out is left alone.
TEST(BodyClamp, PushTakesACentreOutToTheMarginAndStopsItsApproach) {
  const SurfaceCase c = surface_case(shipped_body("meshes/lifebuoy.obj", 1.0, 0.6, 0.6, 0.4, 0.0), 0.019, 1.2);
  const TriangleMesh& rest = c.state.bodies.at(0).mesh;
  const MeshBounds box = mesh_bounds(rest);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const float margin = static_cast<float>(0.05 * c.r);
  int pushed = 0, left = 0, approaching = 0, turned = 0;
  for (int round = 0; round < 3000; ++round) {
    const glm::dquat q = glm::normalize(glm::dquat(1.0 + u(rng), u(rng), u(rng), u(rng)));
    const glm::dmat3 rot = glm::mat3_cast(q);
    const glm::dvec3 t(u(rng), u(rng), u(rng));
    BodyPose pose;
    for (int i = 0; i < 3; ++i) pose.row[i] = Vec3{float(rot[0][i]), float(rot[1][i]), float(rot[2][i])};
    pose.translation = test::to_vec3s({t})[0];
    pose.velocity = Vec3{float(u(rng)), float(u(rng)), float(u(rng))};
    pose.angular_velocity = Vec3{float(3 * u(rng)), float(3 * u(rng)), float(3 * u(rng))};
    const glm::dvec3 c0 = 0.5 * (box.min + box.max);
    pose.centre = test::to_vec3s({rot * c0 + t})[0];
    const BodyPose poses[2] = {BodyPose{}, pose};
    // A rest point near the surface, posed as the engine poses it.
    TriangleMesh posed = rest;
    for (glm::dvec3& v : posed.vertices) {
      const Vec3 pv = posed_position(pose, test::to_vec3s({v})[0]);
      v = glm::dvec3(pv.x, pv.y, pv.z);
    }
    glm::dvec3 p0;
    for (int a = 0; a < 3; ++a) p0[a] = box.min[a] + (0.5 + 0.6 * u(rng)) * (box.max[a] - box.min[a]);
    const glm::dvec3 s0 = nearest_point_on_mesh(rest, p0);
    p0 = s0 + (0.3 * c.r * u(rng)) * glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    const Vec3 xi = posed_position(pose, test::to_vec3s({p0})[0]);
    const Vec3 vi{float(u(rng)), float(u(rng)), float(u(rng))};
    const BodyPush p = body_clamp_push(xi, vi, c.surfaces.view(), poses, margin);
    const glm::dvec3 x(xi.x, xi.y, xi.z);
    const glm::dvec3 qx = nearest_point_on_mesh(posed, x);
    const double d = glm::length(x - qx);
    const double side = inside_mesh(posed, x) ? -d : d;
    if (side >= margin + 1e-6) {
      ++left;
      EXPECT_EQ(p.body, kNoBody);
      EXPECT_EQ(length_squared(p.dx), 0.0f);
      continue;
    }
    if (side > margin - 1e-6) continue;  // at the margin to rounding: either
    ++pushed;
    ASSERT_EQ(p.body, 1u);
    const Vec3 moved = xi + p.dx;
    const glm::dvec3 xm(moved.x, moved.y, moved.z);
    EXPECT_FALSE(inside_mesh(posed, xm));
    // The margin from the surface point it was pushed from; on the ring's concave inner side the
    // faces beside lean in a little (by 1e-5 m at most here, 1 % of the margin).
    const double after_push = distance_to_mesh(posed, xm);
    EXPECT_LE(after_push, margin + 2e-6);
    EXPECT_GE(after_push, 0.98 * margin);
    // The velocity, where one push along the surface's normal at the moved centre did it (a
    // second pass near a concave edge turns the direction): its approach relative to the body
    // at the surface point gone, the rest kept.
    const glm::dvec3 qm = nearest_point_on_mesh(posed, xm);
    const Vec3 n = test::to_vec3s({glm::normalize(xm - qm)})[0];
    if (length(cross(n, (1.0f / length(p.dx)) * p.dx)) > 1e-3f) {
      ++turned;
      continue;
    }
    const Vec3 vb = posed_velocity(pose, test::to_vec3s({qm})[0]);
    const Vec3 before = vi - vb, after = vi + p.dv - vb;
    const float approach = dot(before, n);
    approaching += approach < 0.0f ? 1 : 0;
    // To the difference of the directions (1e-3 at most) times speeds of up to 3 m/s.
    EXPECT_NEAR(dot(after, n), std::max(approach, 0.0f), 3e-3f);
    EXPECT_NEAR(length(after - dot(after, n) * n), length(before - dot(before, n) * n), 3e-3f);
  }
  std::printf("%d pushed (%d approaching, %d turned by a second pass), %d left alone\n", pushed, approaching, turned,
              left);
  EXPECT_GT(pushed, 500);
  EXPECT_LT(turned, pushed / 10);
  EXPECT_GT(left, 500);
  EXPECT_GT(approaching, 200);
}

// On a sampled body, edges and corners included: a centre outside the mesh by 0.3-1.2 r, where
// water stands, is never moved (the nearest sample there is often one of the other face's, whose
// plane runs through the water); a centre inside the mesh by up to 0.4 r always comes out of it.
// Positions random around the body, the boundary rows by brute force over the support.
struct ClampAroundBody {
  int outside = 0, inside = 0, moved_outside = 0, left_inside = 0;
  double deepest_left = 0.0;  // m, of the centres left inside
};

ClampAroundBody clamp_around_body(const nlohmann::json& body, double r, double pool, int want_outside,
                                  int want_inside) {
  const SurfaceCase sc = surface_case(body, r, pool);
  const BodySample& b = sc.state.bodies.at(0);
  const MeshBounds box = mesh_bounds(b.mesh);
  const BodyPose poses[2] = {BodyPose{}, BodyPose{}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const float margin = 0.05f * static_cast<float>(r);
  ClampAroundBody c;
  for (int trial = 0; trial < 400000 && (c.outside < want_outside || c.inside < want_inside); ++trial) {
    glm::dvec3 p;
    for (int a = 0; a < 3; ++a) p[a] = box.min[a] - 1.5 * r + u(rng) * (box.max[a] - box.min[a] + 3.0 * r);
    const double d = distance_to_mesh(b.mesh, p);
    if (d > 1.2 * r) continue;
    const bool in = inside_mesh(b.mesh, p);
    const bool water = !in && d > 0.3 * r, shallow = in && d < 0.4 * r;
    if (!water && !shallow) continue;
    const Vec3 xi = test::to_vec3s({p})[0];
    const BodyPush push = body_clamp_push(xi, Vec3{}, sc.surfaces.view(), poses, margin);
    if (water) {
      ++c.outside;
      c.moved_outside += push.body != kNoBody ? 1 : 0;
    } else {
      ++c.inside;
      const Vec3 moved = xi + push.dx;
      const glm::dvec3 q(moved.x, moved.y, moved.z);
      if (inside_mesh(b.mesh, q)) {
        ++c.left_inside;
        c.deepest_left = std::max(c.deepest_left, distance_to_mesh(b.mesh, q));
      }
    }
  }
  std::printf("%s at r = %g m: %d centres in the water beside it, %d moved; %d inside it, %d left inside "
              "(deepest %.2g m)\n",
              body.value("mesh", std::string("?")).c_str(), r, c.outside, c.moved_outside, c.inside, c.left_inside,
              c.deepest_left);
  EXPECT_GE(c.outside, want_outside);
  EXPECT_GE(c.inside, want_inside);
  return c;
}

TEST(BodyClamp, KeepsTheWaterBesideACubesEdgesAndPushesOutWhatIsInside) {
  const ClampAroundBody c = clamp_around_body(cube(0.5, 0.5, 0.5, 0.2, false), 0.025, 1.0, 1500, 300);
  EXPECT_EQ(c.moved_outside, 0);
  EXPECT_EQ(c.left_inside, 0);
}

// The same around the shipped meshes at their scenes' radii: the lifebuoy's torus (its inner
// side is concave along the ring), the lighthouse and the boat hull. (The clamp before, which
// stood each sample's face plane for the surface, left 73 of 1051 such centres inside the
// lifebuoy, 23 inside the lighthouse and 12 inside the hull, and moved 51 and 93 of the water's.)

TEST(BodyClamp, KeepsTheWaterBesideTheLifebuoyAndPushesOutWhatIsInside) {
  const ClampAroundBody c = clamp_around_body(shipped_body("meshes/lifebuoy.obj", 1.0, 0.6, 0.6, 0.4, 0.0), 0.019, 1.2,
                                              3000, 1000);
  EXPECT_EQ(c.moved_outside, 0);
  EXPECT_EQ(c.left_inside, 0);
}

TEST(BodyClamp, KeepsTheWaterBesideTheLighthouseAndTheHullAndPushesOutWhatIsInside) {
  for (const auto& [body, r] : {std::pair{shipped_body("meshes/lighthouse.obj", 0.6, 1.0, 1.0, 0.0, 0.0), 0.019},
                                std::pair{shipped_body("meshes/boat_hull.obj", 1.0, 1.0, 1.0, 0.5, 20.0), 0.025}}) {
    const ClampAroundBody c = clamp_around_body(body, r, 2.0, 3000, 1000);
    EXPECT_EQ(c.moved_outside, 0) << body["mesh"];
    EXPECT_EQ(c.left_inside, 0) << body["mesh"];
  }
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
      prepare_boundary(c, boundary_input(c, st)));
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
