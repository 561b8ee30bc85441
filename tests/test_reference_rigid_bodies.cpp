// Tests of the reference's rigid bodies (host/reference/reference_rigid_bodies.*, docs/physics.md
// "Rigid bodies"): the boundary volumes by body, the fluid's force and torque by body, and a
// dynamic body's step (semi-implicit Euler, rotation, contacts with the container). The scenes
// are small (the reference is slow) and read from JSON with the shipped unit box mesh, which
// spans [-0.5, 0.5]^2 x [0, 1] before its placement.
#include "scene/body_sampling.h"
#include "reference/reference_rigid_bodies.h"
#include "reference/reference_solver.h"
#include "scene/sampling.h"
#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using dfpbf::InitialState;
using dfpbf::Scene;
using dfpbf::reference::ReferenceBodyState;
using dfpbf::reference::ReferenceSolver;
using nlohmann::json;

constexpr double kR = 0.025;  // s = 0.05, h = 0.1

std::string source_dir() { return DFPBF_SOURCE_DIR; }

// A scene: container [lo, hi], one fluid block [block_lo, block_hi], and the given bodies.
json scene_json(glm::dvec3 lo, glm::dvec3 hi, glm::dvec3 block_lo, glm::dvec3 block_hi, json bodies) {
  json j = dfpbf::test::full_scene_json();
  j["particle_radius"] = kR;
  j["container"] = {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}};
  j["fluid_blocks"] = json::array({{{"min", {block_lo.x, block_lo.y, block_lo.z}},
                                    {"max", {block_hi.x, block_hi.y, block_hi.z}},
                                    {"velocity", {0, 0, 0}}}});
  j["solver"]["epsilon"] = 0.01;
  j["solver"]["viscosity"] = 0.0;
  if (!bodies.empty()) j["bodies"] = bodies;
  return j;
}

// The shipped box, scaled by `scale` with its base's centre at `base`.
json box_body(glm::dvec3 base, double scale, bool dynamic) {
  return {{"mesh", source_dir() + "/scenes/meshes/box.obj"},
          {"position", {base.x, base.y, base.z}},
          {"scale", scale},
          {"dynamic", dynamic}};
}

Scene parse(const json& j) {
  return dfpbf::test::parse_scene_json(j, source_dir() + "/tests/reference-rigid-bodies.json");
}

double relative(const glm::dvec3& a, const glm::dvec3& b) {
  const double scale = std::max(glm::length(b), 1e-300);
  return glm::length(a - b) / scale;
}

// The body's placed mesh at its current pose: x = R (x0 - c0) + c.
std::vector<glm::dvec3> mesh_now(const dfpbf::BodySample& sample, const ReferenceBodyState& s) {
  const glm::dmat3 r = dfpbf::reference::rotation_matrix(s.orientation);
  std::vector<glm::dvec3> out;
  for (const glm::dvec3& x0 : sample.mesh.vertices) out.push_back(r * (x0 - sample.centre) + s.centre);
  return out;
}

// Rotation by `angle` about the unit axis a (Rodrigues), applied to v.
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& a, double angle) {
  return v * std::cos(angle) + glm::cross(a, v) * std::sin(angle) + a * glm::dot(a, v) * (1.0 - std::cos(angle));
}

// V_b = gamma / sum_k W(x_b - x_k) by brute force over every boundary particle k with |x_b - x_k|
// < h, in index order; own_body: only k of b's body.
std::vector<double> brute_force_volumes(const ReferenceSolver& ref, const std::vector<uint32_t>& body, bool own_body) {
  const auto& xb = ref.boundary_positions();
  const double h = 4.0 * kR;
  std::vector<double> v(xb.size());
  for (std::size_t b = 0; b < xb.size(); ++b) {
    double sum = 0.0;
    for (std::size_t k = 0; k < xb.size(); ++k) {
      const glm::dvec3 d = xb[b] - xb[k];
      if (glm::dot(d, d) < h * h && (!own_body || body[k] == body[b])) sum += ref.kernel(d);
    }
    v[b] = ref.boundary_volume_scale() / sum;
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// Volumes

// With only the container, the volumes are the old rule's over all boundary particles, bit for
// bit; and the force by body is the total, bit for bit.
TEST(ReferenceRigidBodies, ContainerOnlyVolumesAndForceAreTheOldRules) {
  const Scene scene = parse(scene_json(glm::dvec3(0.0), glm::dvec3(0.3, 0.3, 0.4), glm::dvec3(0.0),
                                       glm::dvec3(0.3, 0.3, 0.25), json::array()));
  const InitialState st = dfpbf::sample_scene(scene);
  ReferenceSolver ref(scene, st);
  ASSERT_EQ(ref.boundary_bodies().size(), st.boundary_positions.size());
  const std::vector<double> old_rule = brute_force_volumes(ref, ref.boundary_bodies(), false);
  for (std::size_t b = 0; b < old_rule.size(); ++b) ASSERT_EQ(ref.boundary_volumes()[b], old_rule[b]) << b;
  EXPECT_TRUE(ref.bodies().empty());
  for (int k = 0; k < 5; ++k) {
    ref.step();
    EXPECT_EQ(ref.body_force(0), ref.boundary_force());
    EXPECT_EQ(ref.body_torque(0), ref.boundary_torque());
  }
  EXPECT_LT(ref.boundary_force().z, 0.0);  // the column weighs on the floor
  EXPECT_THROW(ref.body_force(1), std::out_of_range);
}

// With bodies, a body particle's volume counts only its own body's particles, and so does a
// container particle's: a static box standing on the floor has its bottom layer r above the
// floor's, well within h, and neither layer thins the other.
TEST(ReferenceRigidBodies, VolumesCountOnlyTheParticlesOfTheirOwnBody) {
  const json bodies = json::array({box_body(glm::dvec3(0.3, 0.3, 0.0), 0.2, false),
                                   box_body(glm::dvec3(0.7, 0.7, 0.3), 0.15, true)});
  const Scene scene = parse(scene_json(glm::dvec3(0.0), glm::dvec3(1.0, 1.0, 0.6), glm::dvec3(0.6, 0.0, 0.0),
                                       glm::dvec3(1.0, 0.3, 0.15), bodies));
  const InitialState st = dfpbf::sample_scene(scene);
  ReferenceSolver ref(scene, st);
  ASSERT_EQ(ref.boundary_bodies(), st.boundary_bodies);
  ASSERT_EQ(st.bodies.size(), 2u);
  const std::vector<double> own = brute_force_volumes(ref, st.boundary_bodies, true);
  const std::vector<double> all = brute_force_volumes(ref, st.boundary_bodies, false);
  int changed[3] = {0, 0, 0};
  for (std::size_t b = 0; b < own.size(); ++b) {
    ASSERT_EQ(ref.boundary_volumes()[b], own[b]) << b;
    if (own[b] != all[b]) ++changed[st.boundary_bodies[b]];
  }
  EXPECT_GT(changed[0], 10);  // floor particles under the static box
  EXPECT_GT(changed[1], 10);  // the static box's bottom layer
  EXPECT_EQ(changed[2], 0);   // the dynamic box touches nothing
}

// ---------------------------------------------------------------------------------------------
// A dynamic body's step, without contact

// Far above a small pool, a thrown box follows semi-implicit Euler exactly (no fluid force, no
// torque): v_n = v_0 + n dt g, c_n = c_0 + dt sum_k v_k; q stays 1 and its particles move rigidly,
// carrying v.
TEST(ReferenceRigidBodies, FreeFallIsSemiImplicitEuler) {
  json body = box_body(glm::dvec3(0.3, 0.3, 1.1), 0.2, true);
  body["velocity"] = {0.2, -0.1, 0.5};
  const Scene scene = parse(scene_json(glm::dvec3(0.0), glm::dvec3(0.6, 0.6, 1.6), glm::dvec3(0.0),
                                       glm::dvec3(0.6, 0.6, 0.2), json::array({body})));
  const InitialState st = dfpbf::sample_scene(scene);
  ASSERT_GT(st.fluid_positions.size(), 300u);
  const dfpbf::BodySample& sample = st.bodies.at(0);
  ReferenceSolver ref(scene, st);
  glm::dvec3 v = sample.velocity, c = sample.centre;
  const double dt = scene.time.dt;
  for (int n = 1; n <= 30; ++n) {
    EXPECT_EQ(ref.body_force(1), glm::dvec3(0.0)) << n;  // no fluid near it
    ref.step();
    v += dt * scene.gravity;
    c += dt * v;
    const ReferenceBodyState& s = ref.bodies().at(0);
    ASSERT_LT(relative(s.velocity, v), 1e-12) << n;
    ASSERT_LT(relative(s.centre, c), 1e-12) << n;
    EXPECT_EQ(s.orientation, glm::dquat(1.0, 0.0, 0.0, 0.0)) << n;
    EXPECT_EQ(s.angular_velocity, glm::dvec3(0.0)) << n;
  }
  EXPECT_GT(glm::length(c - sample.centre), 0.02);  // it did move
  const auto& xb = ref.boundary_positions();
  const auto& x0 = st.boundary_positions;
  double worst = 0.0;
  for (std::size_t i = sample.first; i < sample.first + sample.count; ++i) {
    EXPECT_LT(relative(ref.boundary_velocities()[i], v), 1e-12) << i;
    EXPECT_LT(glm::length((xb[i] - c) - (x0[i] - sample.centre)), 1e-12) << i;
    for (std::size_t j = sample.first; j < i; ++j)
      worst = std::max(worst, std::abs(glm::length(xb[i] - xb[j]) - glm::length(x0[i] - x0[j])));
  }
  EXPECT_LT(worst, 1e-12);
  // The container's particles stay, at rest.
  for (std::size_t i = 0; i < sample.first; ++i) {
    ASSERT_EQ(xb[i], x0[i]);
    ASSERT_EQ(ref.boundary_velocities()[i], glm::dvec3(0.0));
  }
}

// Without gravity and fluid near it, a box (a cube: every axis principal) spinning about a
// tilted axis keeps omega, and q after N steps is the rotation of each step's exact
// increment, 2 atan(dt |omega| / 2) about the axis (normalise(1 + dt/2 (0, omega))), which is
// |omega| N dt to third order in dt |omega|. Its particles turn with it about the centre.
TEST(ReferenceRigidBodies, SpinAboutAPrincipalAxisKeepsOmega) {
  const glm::dvec3 axis(0.6, 0.0, 0.8);
  const double speed = 1.0;  // rad/s
  json body = box_body(glm::dvec3(0.6, 0.6, 0.5), 0.2, true);
  body["angular_velocity"] = {speed * axis.x, speed * axis.y, speed * axis.z};
  json j = scene_json(glm::dvec3(0.0), glm::dvec3(1.0), glm::dvec3(0.0), glm::dvec3(0.15), json::array({body}));
  j["gravity"] = {0, 0, 0};
  const Scene scene = parse(j);
  const InitialState st = dfpbf::sample_scene(scene);
  const dfpbf::BodySample& sample = st.bodies.at(0);
  ReferenceSolver ref(scene, st);
  const int steps = 40;
  const double dt = scene.time.dt;
  for (int n = 1; n <= steps; ++n) {
    ref.step();
    const ReferenceBodyState& s = ref.bodies().at(0);
    ASSERT_NEAR(glm::length(s.angular_velocity), speed, 1e-9 * speed) << n;
    ASSERT_LT(glm::length(glm::normalize(s.angular_velocity) - axis), 1e-9) << n;
    ASSERT_EQ(ref.body_force(1), glm::dvec3(0.0)) << n;
    ASSERT_EQ(s.centre, sample.centre) << n;
  }
  const ReferenceBodyState& s = ref.bodies().at(0);
  const auto quat = [&](double angle) {
    return glm::dquat(std::cos(angle / 2), std::sin(angle / 2) * axis.x, std::sin(angle / 2) * axis.y,
                      std::sin(angle / 2) * axis.z);
  };
  const auto distance = [](const glm::dquat& a, const glm::dquat& b) {
    return std::sqrt((a.w - b.w) * (a.w - b.w) + (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                     (a.z - b.z) * (a.z - b.z));
  };
  const double exact_increment = 2.0 * std::atan(dt * speed / 2.0);
  EXPECT_LT(distance(s.orientation, quat(steps * exact_increment)), 1e-12);
  EXPECT_LT(distance(s.orientation, quat(speed * steps * dt)), 1e-6);
  EXPECT_GT(distance(s.orientation, quat(0.0)), 0.05);  // it did turn (0.2 rad)
  for (std::size_t i = sample.first; i < sample.first + sample.count; ++i) {
    const glm::dvec3 expected =
        sample.centre + rotate(st.boundary_positions[i] - sample.centre, axis, steps * exact_increment);
    EXPECT_LT(glm::length(ref.boundary_positions()[i] - expected), 1e-12) << i;
    const glm::dvec3 ub = glm::cross(s.angular_velocity, ref.boundary_positions()[i] - s.centre);
    EXPECT_LT(glm::length(ref.boundary_velocities()[i] - ub), 1e-12) << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Contacts with the container and a static body

// The lowest and highest coordinate along `axis` of the body's mesh and of its particles now.
struct Extent {
  double mesh_min = 1e300, mesh_max = -1e300, particle_min = 1e300, particle_max = -1e300;
};
Extent extent_of(const ReferenceSolver& ref, const dfpbf::BodySample& sample, std::size_t body, int axis) {
  Extent e;
  for (const glm::dvec3& x : mesh_now(sample, ref.bodies().at(body))) {
    e.mesh_min = std::min(e.mesh_min, x[axis]);
    e.mesh_max = std::max(e.mesh_max, x[axis]);
  }
  for (std::size_t i = sample.first; i < sample.first + sample.count; ++i) {
    e.particle_min = std::min(e.particle_min, ref.boundary_positions()[i][axis]);
    e.particle_max = std::max(e.particle_max, ref.boundary_positions()[i][axis]);
  }
  return e;
}
Extent extent(const ReferenceSolver& ref, const dfpbf::BodySample& sample, int axis) {
  return extent_of(ref, sample, 0, axis);
}

// The body's mesh (its vertices at the pose) inside the container, to rounding (docs/physics.md
// "Contacts": the container's contacts are the mesh's vertices, and the pushes leave none).
void expect_mesh_inside(const ReferenceSolver& ref, const Scene& scene, const dfpbf::BodySample& sample, int n) {
  for (const glm::dvec3& x : mesh_now(sample, ref.bodies().at(0))) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(x[a], scene.container.min[a] - 1e-9) << "step " << n << " axis " << a;
      ASSERT_LE(x[a], scene.container.max[a] + 1e-9) << "step " << n << " axis " << a;
    }
  }
}

// Every particle of the body keeps the inset d from every wall: the layer lies d inside the
// (convex) mesh, so a mesh inside the container keeps it there, to rounding.
void expect_layer_inside(const ReferenceSolver& ref, const Scene& scene, const dfpbf::BodySample& sample, int n) {
  const double d = dfpbf::body_layer_inset(kR);
  for (std::size_t i = sample.first; i < sample.first + sample.count; ++i) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(ref.boundary_positions()[i][a], scene.container.min[a] + d - 1e-9) << "step " << n << " axis " << a;
      ASSERT_LE(ref.boundary_positions()[i][a], scene.container.max[a] - d + 1e-9) << "step " << n << " axis " << a;
    }
  }
}

// Bare floor: the fluid is one particle resting in a far corner (a block of a few particles
// would spread over the floor and reach the box), and the box's mass is 8 kg.
Scene bare_floor_scene(json body) {
  return parse(scene_json(glm::dvec3(0.0), glm::dvec3(1.0, 1.0, 0.6), glm::dvec3(0.0), glm::dvec3(0.1),
                          json::array({body})));
}

// The contacts of a box at its pose: the container's are its mesh's vertices, listed vertex by
// vertex (axes x, y, z, min side then max), with d = min_a - p_a or p_a - max_a and no r offset.
TEST(ReferenceRigidBodies, ContainerContactsAreTheMeshVertices) {
  const Scene scene = bare_floor_scene(box_body(glm::dvec3(0.5, 0.5, 0.0), 0.2, true));
  const InitialState st = dfpbf::sample_scene(scene);
  const dfpbf::BodySample& sample = st.bodies.at(0);
  ASSERT_EQ(sample.mesh.vertices.size(), 8u);
  ReferenceSolver ref(scene, st);
  ReferenceBodyState pose = ref.bodies().at(0);
  // Resting on the floor exactly: no contact (d > 0 only); its layer's r above it does not count.
  const dfpbf::reference::ReferenceRigidBodies rigid(scene, st);
  EXPECT_TRUE(rigid.contacts(0, pose).empty());
  // 1 mm down and 0.41 m along x: the base's four vertices in the floor, the +x face's four past
  // the wall at x = 1 (0.41 + 0.5 + 0.1 = 1.01).
  pose.centre += glm::dvec3(0.41, 0.0, -0.001);
  const auto list = rigid.contacts(0, pose);
  std::vector<dfpbf::reference::BodyContact> expected;
  for (const glm::dvec3& x0 : sample.mesh.vertices) {
    const glm::dvec3 p = x0 - sample.centre + pose.centre;
    if (p.x > 1.0) expected.push_back({p, glm::dvec3(-1, 0, 0), p.x - 1.0});
    if (p.z < 0.0) expected.push_back({p, glm::dvec3(0, 0, 1), 0.0 - p.z});
  }
  ASSERT_EQ(list.size(), 8u);
  ASSERT_EQ(list.size(), expected.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_LT(glm::length(list[i].point - expected[i].point), 1e-15) << i;
    EXPECT_EQ(list[i].normal, expected[i].normal) << i;
    EXPECT_NEAR(list[i].depth, expected[i].depth, 1e-15) << i;
  }
}

// A box dropped onto the bare floor: its mesh never goes below the floor (beyond rounding), it
// ends on it, and it comes to rest: with accumulated impulses the 20 sweeps take back what they
// gave too much, so less than 1e-3 m/s is left after the contacts of each step once it has
// settled (one step of gravity adds dt |g| = 0.049 m/s). Returns the first step from which it
// stays at rest to the end, 0 if it never does.
int drop_box(const json& body, int steps, int at_rest_from) {
  const Scene scene = bare_floor_scene(body);
  const InitialState st = dfpbf::sample_scene(scene);
  const dfpbf::BodySample& sample = st.bodies.at(0);
  ReferenceSolver ref(scene, st);
  const double floor = scene.container.min.z;
  int rest = 0;
  glm::dvec3 rest_centre(0.0);
  for (int n = 1; n <= steps; ++n) {
    ref.step();
    expect_mesh_inside(ref, scene, sample, n);
    expect_layer_inside(ref, scene, sample, n);
    const Extent e = extent(ref, sample, 2);
    EXPECT_GE(e.mesh_min, floor - 1e-9) << n;
    EXPECT_EQ(ref.body_force(1), glm::dvec3(0.0)) << n;  // no fluid near it
    const ReferenceBodyState& s = ref.bodies().at(0);
    const bool still = glm::length(s.velocity) < 1e-3;
    if (!still) rest = 0;
    if (still && rest == 0) rest = n;
    if (n == at_rest_from) rest_centre = s.centre;
    if (n >= at_rest_from) {
      EXPECT_LT(glm::length(s.velocity), 1e-3) << n;
      EXPECT_NEAR(e.mesh_min, floor, 1e-9) << n;  // on the floor
      EXPECT_LT(glm::length(s.centre - rest_centre), 1e-3) << n;
    }
  }
  return rest;
}

// Flat, from 0.1 m: it lands at 1.37 m/s after 28 steps (0.1 = g t^2 / 2 at t = 0.143 s) and is
// at rest from the next step on (measured: 9e-9 m/s left).
TEST(ReferenceRigidBodies, DroppedBoxComesToRestOnTheFloor) {
  const int rest = drop_box(box_body(glm::dvec3(0.6, 0.6, 0.1), 0.2, true), 120, 35);
  EXPECT_GE(rest, 28);
  EXPECT_LE(rest, 30);
}

// Tilted about every axis, spinning and moving sideways, from 0.25 m: it lands on a corner
// (step 36), tumbles onto a face and comes to rest there (measured: from step 97 on, 9e-9 m/s
// left; the fluid particle in the corner would reach it after about 190 steps).
TEST(ReferenceRigidBodies, TiltedSpinningBoxDroppedComesToRestOnTheFloor) {
  json body = box_body(glm::dvec3(0.5, 0.5, 0.25), 0.2, true);
  body["rotation"] = {25.0, 40.0, 10.0};
  body["angular_velocity"] = {1.0, -2.0, 0.5};
  body["velocity"] = {0.3, 0.0, 0.0};
  const int rest = drop_box(body, 150, 110);
  EXPECT_GT(rest, 0);
}

// A box sliding on the floor at 1 m/s (friction 0.5) slows down at mu |g| (Coulomb: the
// accumulated friction impulse of its four base vertices reaches mu P_n exactly while it
// slides), stays flat on the floor, and stops.
TEST(ReferenceRigidBodies, BoxSlidingOnTheFloorSlowsDownAtMuG) {
  json body = box_body(glm::dvec3(0.5, 0.5, 0.0), 0.2, true);
  body["velocity"] = {1.0, 0.0, 0.0};
  body["friction"] = 0.5;
  const Scene scene = bare_floor_scene(body);
  const InitialState st = dfpbf::sample_scene(scene);
  ReferenceSolver ref(scene, st);
  double v5 = 0.0, v25 = 0.0;
  for (int n = 1; n <= 80; ++n) {
    ref.step();
    expect_mesh_inside(ref, scene, st.bodies.at(0), n);
    expect_layer_inside(ref, scene, st.bodies.at(0), n);
    const ReferenceBodyState& s = ref.bodies().at(0);
    EXPECT_NEAR(extent(ref, st.bodies.at(0), 2).mesh_min, scene.container.min.z, 1e-9) << n;
    EXPECT_LT(glm::length(s.angular_velocity), 1e-6) << n;
    if (n == 5) v5 = s.velocity.x;
    if (n == 25) v25 = s.velocity.x;
  }
  const double deceleration = (v5 - v25) / (20 * scene.time.dt);
  EXPECT_NEAR(deceleration / (0.5 * std::abs(scene.gravity.z)), 1.0, 1e-6) << deceleration;
  EXPECT_LT(glm::length(ref.bodies().at(0).velocity), 1e-3);  // stopped
}

// A box thrown sideways at 4 m/s at the +x wall, spinning about a tilted axis, never has a mesh
// vertex past any wall (beyond rounding) however it tumbles: the first vertex that reaches the
// wall (after about 18 steps of 0.02 m) leaves it with no speed into it or away from it
// (restitution 0), and the box ends at rest on the floor (measured: from step 97 on).
TEST(ReferenceRigidBodies, SpinningBoxThrownAtAWallDoesNotPassIt) {
  json body = box_body(glm::dvec3(0.5, 0.5, 0.2), 0.2, true);
  body["velocity"] = {4.0, 0.0, 0.0};
  body["angular_velocity"] = {2.0, 3.0, 5.0};
  const Scene scene = bare_floor_scene(body);
  const InitialState st = dfpbf::sample_scene(scene);
  const dfpbf::BodySample& sample = st.bodies.at(0);
  ReferenceSolver ref(scene, st);
  const double wall = scene.container.max.x;
  int hit = 0;
  for (int n = 1; n <= 150; ++n) {
    ref.step();
    expect_mesh_inside(ref, scene, sample, n);
    expect_layer_inside(ref, scene, sample, n);
    EXPECT_EQ(ref.body_force(1), glm::dvec3(0.0)) << n;  // no fluid near it
    const ReferenceBodyState& s = ref.bodies().at(0);
    if (hit == 0 && extent(ref, sample, 0).mesh_max > wall - 1e-9) {
      hit = n;
      for (const glm::dvec3& x : mesh_now(sample, s)) {
        if (x.x < wall - 1e-9) continue;
        const glm::dvec3 u = s.velocity + glm::cross(s.angular_velocity, x - s.centre);
        EXPECT_NEAR(u.x, 0.0, 1e-6) << n;
      }
      EXPECT_LT(s.velocity.x, 1.0) << n;  // the wall took most of its 4 m/s
    }
    if (n >= 110) {
      EXPECT_LT(glm::length(s.velocity), 1e-3) << n;
      EXPECT_NEAR(extent(ref, sample, 2).mesh_min, scene.container.min.z, 1e-9) << n;
    }
  }
  EXPECT_GE(hit, 17);
  EXPECT_LE(hit, 19);
}

// A box dropped onto a static box standing on the floor lands on it: its layer never comes
// closer than 2r to the static layer (the static-body contacts, d = 2r - |p - q|), and it stays
// on top.
TEST(ReferenceRigidBodies, BoxDroppedOnAStaticBoxStaysOnIt) {
  const json bodies = json::array({box_body(glm::dvec3(0.6, 0.6, 0.0), 0.3, false),
                                   box_body(glm::dvec3(0.6, 0.6, 0.35), 0.15, true)});
  const Scene scene = parse(scene_json(glm::dvec3(0.0), glm::dvec3(1.0, 1.0, 0.8), glm::dvec3(0.0),
                                       glm::dvec3(0.1), bodies));
  const InitialState st = dfpbf::sample_scene(scene);
  const dfpbf::BodySample& base = st.bodies.at(0);
  const dfpbf::BodySample& top = st.bodies.at(1);
  ReferenceSolver ref(scene, st);
  const auto& xb = ref.boundary_positions();
  double closest = 1e300;
  for (int n = 1; n <= 100; ++n) {
    ref.step();
    for (std::size_t i = top.first; i < top.first + top.count; ++i)
      for (std::size_t j = base.first; j < base.first + base.count; ++j)
        closest = std::min(closest, glm::length(xb[i] - xb[j]));
    ASSERT_GE(closest, 2.0 * dfpbf::body_layer_inset(kR) - 1e-9) << n;
  }
  EXPECT_LT(closest, 2.0 * dfpbf::body_layer_inset(kR) + 1e-3);  // it did land
  // Resting on the static box's top face (z = 0.3): its base 0.3 m up, within r.
  const Extent e = extent_of(ref, top, 1, 2);
  EXPECT_NEAR(e.mesh_min, 0.3, kR);
  EXPECT_EQ(ref.bodies().at(0).centre, base.centre);
}

// ---------------------------------------------------------------------------------------------
// The fluid's force by body

// A static box fully submerged in a resting column: the container's and the box's forces add up
// to the total, and the box feels its buoyancy rho0 |g| V (averaged over steps 101-160, within
// 25 %: the column still breathes, and the box's Poisson-disk layer is coarse at 3 spacings a side).
TEST(ReferenceRigidBodies, SubmergedStaticBoxFeelsItsBuoyancy) {
  const json bodies = json::array({box_body(glm::dvec3(0.2, 0.2, 0.13), 0.15, false)});
  const Scene scene = parse(scene_json(glm::dvec3(0.0), glm::dvec3(0.4, 0.4, 0.6), glm::dvec3(0.0),
                                       glm::dvec3(0.4, 0.4, 0.45), bodies));
  const InitialState st = dfpbf::sample_scene(scene);
  ASSERT_GT(st.fluid_positions.size(), 300u);
  const dfpbf::BodySample& sample = st.bodies.at(0);
  ReferenceSolver ref(scene, st);
  double fz = 0.0;
  const int settle = 100, window = 60;
  for (int n = 1; n <= settle + window; ++n) {
    ref.step();
    const glm::dvec3 total = ref.boundary_force();
    ASSERT_LT(relative(ref.body_force(0) + ref.body_force(1), total), 1e-12) << n;
    ASSERT_LT(relative(ref.body_torque(0) + ref.body_torque(1), ref.boundary_torque()), 1e-12) << n;
    if (n > settle) fz += ref.body_force(1).z / window;
  }
  // The static box never moves.
  for (std::size_t i = sample.first; i < sample.first + sample.count; ++i)
    ASSERT_EQ(ref.boundary_positions()[i], st.boundary_positions[i]);
  EXPECT_EQ(ref.bodies().at(0).centre, sample.centre);
  const double buoyancy = scene.rest_density * std::abs(scene.gravity.z) * sample.volume;
  EXPECT_GT(fz, 0.0);
  EXPECT_NEAR(fz / buoyancy, 1.0, 0.25) << "mean F_z " << fz << " N, rho0 g V " << buoyancy << " N";
}

}  // namespace
