// Rigid bodies without the fluid's say: mass properties, the inset layer, the scene keys, the
// sampling, the backends' posed boundary, and the dynamics and contacts of docs/physics.md
// ("Rigid bodies") where the fluid is far away.
#include "body_test_support.h"
#include "engine_test_support.h"
#include "scene_test_support.h"

#include "engine/boundary_set.h"
#include "engine/rigid_bodies.h"
#include "scene/body_sampling.h"
#include "scene/mesh_properties.h"
#include "scene/scene_printer.h"

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace dfpbf {
namespace {

TriangleMesh shipped(const std::string& name) { return load_obj_mesh(test::scenes_dir() + "/meshes/" + name); }

TEST(RigidBodies, BoxMassPropertiesAreTheCuboids) {
  const TriangleMesh box = placed(shipped("box.obj"), MeshPlacement{glm::dvec3(1, 2, 3), glm::dvec3(0), 0.5});
  const MassProperties m = mass_properties(box, 800.0);
  const double side = 0.5, mass = 800.0 * side * side * side;
  EXPECT_NEAR(m.volume, side * side * side, 1e-12);
  EXPECT_NEAR(m.mass, mass, 1e-9);
  EXPECT_NEAR(glm::length(m.centre - glm::dvec3(1, 2, 3.25)), 0.0, 1e-12);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(m.inertia[a][b], a == b ? mass * side * side / 6.0 : 0.0, 1e-10);
}

TEST(RigidBodies, RotatedBoxInertiaRotatesWithIt) {
  // A 2:1:1 cuboid rotated 90 degrees about z swaps its x and y moments.
  TriangleMesh m = shipped("box.obj");
  for (glm::dvec3& v : m.vertices) v.x *= 2.0;
  const MassProperties a = mass_properties(m, 1.0);
  const MassProperties b = mass_properties(placed(m, MeshPlacement{glm::dvec3(0), glm::dvec3(0, 0, 90), 1.0}), 1.0);
  EXPECT_NEAR(a.inertia[0][0], b.inertia[1][1], 1e-9);
  EXPECT_NEAR(a.inertia[1][1], b.inertia[0][0], 1e-9);
  EXPECT_NEAR(a.inertia[2][2], b.inertia[2][2], 1e-9);
  EXPECT_GT(a.inertia[1][1], a.inertia[0][0] * 1.5);
}

TEST(RigidBodies, InsetMovesEveryFaceOfABoxInByTheDistance) {
  const TriangleMesh box = shipped("box.obj");
  const TriangleMesh in = inset_mesh(box, 0.1);
  const MeshBounds b = mesh_bounds(in);
  EXPECT_NEAR(glm::length(b.min - glm::dvec3(-0.4, -0.4, 0.1)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(b.max - glm::dvec3(0.4, 0.4, 0.9)), 0.0, 1e-12);
  EXPECT_NEAR(mesh_volume(in), 0.8 * 0.8 * 0.8, 1e-12);
}

TEST(RigidBodies, InsetTorusShrinksItsTubeByTheDistance) {
  // A point of the tube's outer equator moves in along the radius, the major radius stays.
  const TriangleMesh torus = shipped("lifebuoy.obj");
  const TriangleMesh in = inset_mesh(torus, 0.02);
  const MeshBounds a = mesh_bounds(torus), b = mesh_bounds(in);
  EXPECT_NEAR(a.max.x - b.max.x, 0.02, 0.002);
  EXPECT_NEAR(a.max.z - b.max.z, 0.02, 0.002);
  // The tube's cross-section, a 16-gon of inradius 0.07 cos(pi/16) m, loses 0.02 m of its
  // inradius: the volume goes with its square (the ring's length stays).
  const double inradius = 0.07 * std::cos(M_PI / 16.0);
  const double expected = std::pow((inradius - 0.02) / inradius, 2.0);
  EXPECT_NEAR(mesh_volume(in) / mesh_volume(torus), expected, 0.02 * expected);
}

TEST(RigidBodies, WindingNumberTellsInsideFromOutside) {
  const TriangleMesh tower = shipped("lighthouse.obj");
  EXPECT_TRUE(inside_mesh(tower, glm::dvec3(0, 0, 1.0)));
  EXPECT_TRUE(inside_mesh(tower, glm::dvec3(0.2, 0, 0.05)));
  EXPECT_FALSE(inside_mesh(tower, glm::dvec3(0.35, 0, 1.0)));
  EXPECT_FALSE(inside_mesh(tower, glm::dvec3(0, 0, 2.2)));
  EXPECT_NEAR(winding_number(tower, glm::dvec3(0, 0, 1.0)), 1.0, 1e-9);
}

nlohmann::json box_body(double x, double y, double z, double scale, bool dynamic) {
  return {{"name", "box"}, {"mesh", "meshes/box.obj"}, {"position", {x, y, z}}, {"scale", scale}, {"dynamic", dynamic},
          {"density", 500}};
}

TEST(RigidBodies, SceneKeysReadAndPrintBack) {
  const Scene s = test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.05, box_body(0.5, 0.5, 0.5, 0.2, true)));
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_TRUE(s.bodies[0].dynamic);
  EXPECT_EQ(s.bodies[0].mesh_path, test::scenes_dir() + "/meshes/box.obj");
  EXPECT_TRUE(s.has_dynamic_bodies());
  const Scene again = parse_scene(scene_to_json_text(s), test::scene_origin_in_scenes());
  EXPECT_EQ(again.bodies[0].density, 500.0);
  EXPECT_EQ(again.bodies[0].scale, 0.2);
}

TEST(RigidBodies, RefusesAMissingMeshNamingTheKey) {
  nlohmann::json body = box_body(0.5, 0.5, 0.5, 0.2, true);
  body["mesh"] = "meshes/no_such.obj";
  test::expect_scene_error([&] { test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.05, body)); },
                           {"bodies[0].mesh", "no_such.obj"}, test::scene_origin_in_scenes());
}

TEST(RigidBodies, RefusesAnOpenMeshNamingTheFileAndTheEdge) {
  const std::string path = testing::TempDir() + "open_box.obj";
  {
    std::ifstream in(test::scenes_dir() + "/meshes/box.obj");
    std::ofstream out(path);
    std::string line;
    bool dropped = false;
    while (std::getline(in, line)) {
      if (!dropped && line.rfind("f ", 0) == 0) {
        dropped = true;  // one triangle gone: the box has a hole
        continue;
      }
      out << line << "\n";
    }
  }
  nlohmann::json body = box_body(0.5, 0.5, 0.5, 0.2, false);
  body["mesh"] = path;
  test::expect_scene_error([&] { test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.05, body)); },
                           {"bodies[0].mesh", "open_box.obj", "not closed: edge"}, test::scene_origin_in_scenes());
}

TEST(RigidBodies, RefusesAMeshThinnerThanTwiceItsInset) {
  // The lifebuoy at an eighth of its size: a tube 0.00875 m in radius, thinner than twice the
  // layer's inset (2 x 0.65 r = 0.0325 m at r = 0.025).
  nlohmann::json body = box_body(0.5, 0.5, 0.5, 0.125, true);
  body["mesh"] = "meshes/lifebuoy.obj";
  const Scene s = test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.025, body));
  test::expect_scene_error([&] { sample_scene(s); }, {"bodies[0].mesh", "too thin for particle_radius"},
                           test::scene_origin_in_scenes());
}

TEST(RigidBodies, RefusesABodyOutsideTheContainer) {
  test::expect_scene_error(
      [&] { test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.05, box_body(0.95, 0.5, 0.5, 0.2, true))); },
      {"bodies[0]", "inside the container"}, test::scene_origin_in_scenes());
}

TEST(RigidBodies, SamplingPutsTheLayerInsideTheMeshAndTakesTheFluidItDisplaces) {
  const Scene s = test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.5, 0.025, box_body(0.5, 0.5, 0.2, 0.2, false)));
  const InitialState st = sample_scene(s);
  ASSERT_EQ(st.bodies.size(), 1u);
  const BodySample& b = st.bodies[0];
  ASSERT_GT(b.count, 100u);
  ASSERT_EQ(st.boundary_bodies.size(), st.boundary_positions.size());
  // Every sample on the cube [0.4, 0.6]^2 x [0.2, 0.4] moved in by the inset d: on a face of the
  // inner cube.
  const double r = s.particle_radius, d = body_layer_inset(r);
  for (std::size_t k = b.first; k < b.first + b.count; ++k) {
    EXPECT_EQ(st.boundary_bodies[k], 1u);
    const glm::dvec3 p = st.boundary_positions[k];
    const glm::dvec3 lo(0.4 + d, 0.4 + d, 0.2 + d), hi(0.6 - d, 0.6 - d, 0.4 - d);
    double face = 1e9;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a], lo[a] - 1e-9);
      EXPECT_LE(p[a], hi[a] + 1e-9);
      face = std::min({face, std::abs(p[a] - lo[a]), std::abs(p[a] - hi[a])});
    }
    EXPECT_LT(face, 1e-9) << "sample " << k << " is not on the inner cube's surface";
  }
  // No fluid inside the cube, none within 1.5 r of its layer, and about its volume gone.
  const Scene no_body = [&] { Scene t = s; t.bodies.clear(); return t; }();
  const std::size_t before = sample_scene(no_body).fluid_positions.size();
  for (const glm::dvec3& p : st.fluid_positions) {
    EXPECT_FALSE(inside_mesh(b.mesh, p));
    for (std::size_t k = b.first; k < b.first + b.count; ++k)
      ASSERT_GE(glm::length(p - st.boundary_positions[k]), 1.5 * r - 1e-9);
  }
  const double taken = static_cast<double>(before - st.fluid_positions.size()) * std::pow(2.0 * r, 3);
  EXPECT_GT(taken, 0.008 * 0.9);
  EXPECT_LT(taken, 0.008 * 2.0);
}

// A body is sampled at its own spacing (bodies[i].spacing), whatever the container's.
TEST(RigidBodies, ABodyIsSampledAtItsOwnSpacingNotTheContainers) {
  const Scene base = test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.5, 0.025, box_body(0.5, 0.5, 0.2, 0.2, false)));
  auto body_samples = [](const Scene& s) {
    const InitialState st = sample_scene(s);
    const BodySample& b = st.bodies.at(0);
    return std::vector<glm::dvec3>(st.boundary_positions.begin() + static_cast<long>(b.first),
                                   st.boundary_positions.begin() + static_cast<long>(b.first + b.count));
  };
  const std::vector<glm::dvec3> at_r = body_samples(base);
  Scene coarse_walls = base;
  coarse_walls.boundary_spacing = 1.7;
  EXPECT_LT(sample_scene(coarse_walls).boundary_positions.size(), sample_scene(base).boundary_positions.size());
  EXPECT_EQ(body_samples(coarse_walls), at_r) << "the container's spacing changed the body's samples";
  Scene coarse_body = base;
  coarse_body.bodies[0].spacing = 1.5;
  const std::vector<glm::dvec3> wide = body_samples(coarse_body);
  const double r = base.particle_radius;
  for (std::size_t a = 0; a < wide.size(); ++a)
    for (std::size_t b = a + 1; b < wide.size(); ++b)
      ASSERT_GE(glm::length(wide[a] - wide[b]), 1.5 * r * (1.0 - 1e-9)) << a << ", " << b;
  // Poisson-disk samples cover a surface at about one per b^2: 1.5^2 = 2.25 times fewer.
  const double ratio = static_cast<double>(at_r.size()) / static_cast<double>(wide.size());
  EXPECT_GT(ratio, 1.7);
  EXPECT_LT(ratio, 2.9);
}

TEST(RigidBodies, ABodysVolumesCountItsOwnParticlesOnly) {
  // A body touching the container: its particles' volumes are those of the body alone.
  const Scene s = test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.025, box_body(0.5, 0.5, 0.0, 0.2, false)));
  const InitialState st = sample_scene(s);
  const EngineConfig c = make_engine_config(s);
  const BoundarySet both = prepare_boundary(c, BoundaryInput{to_vec3s(st.boundary_positions), {}, st.boundary_bodies, {}});
  const std::vector<glm::dvec3> alone_x(st.boundary_positions.begin() + static_cast<long>(st.bodies[0].first),
                                        st.boundary_positions.end());
  const BoundarySet alone = prepare_boundary(c, BoundaryInput{to_vec3s(alone_x), {}, {}, {}});
  std::vector<float> a, b;
  for (std::size_t k = 0; k < both.x.size(); ++k)
    if (both.body[k] == 1) a.push_back(both.volume[k]);
  b = alone.volume;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << k;
}

TEST(RigidBodies, PosedBoundaryIsTheSetPreparedAtThePose) {
  const Scene s = test::parse_in_scenes(test::pool_with_body(1.0, 1.0, 0.3, 0.025, box_body(0.5, 0.5, 0.5, 0.2, true)));
  const InitialState st = sample_scene(s);
  const EngineConfig c = make_engine_config(s);
  const BoundarySet rest = prepare_boundary(c, BoundaryInput{to_vec3s(st.boundary_positions), {}, st.boundary_bodies, {}});
  std::vector<BodyPose> poses(2);
  const glm::dquat q = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)));
  const glm::dmat3 r = glm::mat3_cast(q);
  for (int row = 0; row < 3; ++row)
    poses[1].row[row] = Vec3{float(r[0][row]), float(r[1][row]), float(r[2][row])};
  poses[1].translation = Vec3{0.01f, -0.02f, 0.05f};
  poses[1].velocity = Vec3{0.1f, 0.0f, -0.2f};
  poses[1].angular_velocity = Vec3{0.0f, 0.0f, 1.0f};
  poses[1].centre = Vec3{0.5f, 0.5f, 0.6f};
  const BoundarySet moved = posed_boundary(c, rest, poses);
  ASSERT_EQ(moved.x.size(), rest.x.size());
  EXPECT_TRUE(moved.moving);
  // The same particles: for each, its position is the pose of a rest particle of the same body,
  // the sort is the grid's, and the container's particles did not move by a bit.
  std::vector<BoundaryInput> in(1);
  for (std::size_t k = 0; k < rest.x.size(); ++k) {
    const Vec3 x = posed_position(poses[rest.body[k]], rest.x[k]);
    in[0].x.push_back(x);
    in[0].v.push_back(posed_velocity(poses[rest.body[k]], x));
    in[0].body.push_back(rest.body[k]);
  }
  const BoundarySet fresh = prepare_boundary(c, in[0]);
  ASSERT_EQ(fresh.cell_start, moved.cell_start);
  for (std::size_t k = 0; k < moved.x.size(); ++k) {
    ASSERT_EQ(moved.x[k].x, fresh.x[k].x);
    ASSERT_EQ(moved.x[k].z, fresh.x[k].z);
    ASSERT_EQ(moved.v[k].y, fresh.v[k].y);
    ASSERT_EQ(moved.body[k], fresh.body[k]);
    // Weighed again at the pose, the volumes differ from the carried ones by float rounding only.
    ASSERT_NEAR(moved.volume[k], fresh.volume[k], 1e-4 * fresh.volume[k]) << "a rigid motion keeps the volumes";
  }
}

// A box with a little water in one corner, far from the body.
nlohmann::json corner_pool(double height, const nlohmann::json& body) {
  nlohmann::json j = test::pool_with_body(1.0, height, 0.3, 0.05, body);
  j["fluid_blocks"] = nlohmann::json::array({{{"min", {0, 0, 0}}, {"max", {0.3, 0.3, 0.3}}}});
  return j;
}

// A body in the air above a small pool: it falls as semi-implicit Euler says, turning as the
// free rotation does, until it touches the floor, which it never passes.
TEST(RigidBodies, FreeFallIsSemiImplicitEulerAndTheFloorStopsIt) {
  const Scene s = test::parse_in_scenes(corner_pool(1.2, box_body(0.7, 0.7, 0.8, 0.2, true)));
  const InitialState st = sample_scene(s);
  RigidBodies bodies(s, st);
  const double dt = 0.005, g = 9.81;
  glm::dvec3 c = bodies.state(0).centre, v(0.0);
  for (int n = 0; n < 20; ++n) {
    bodies.advance(dt, {});
    v.z -= dt * g;
    c += dt * v;
    ASSERT_NEAR(glm::length(bodies.state(0).centre - c), 0.0, 1e-12) << n;
  }
  EXPECT_EQ(bodies.state(0).orientation, glm::dquat(1, 0, 0, 0));
  // On to the floor (the pool is at the other corner): it comes to rest on it.
  double lowest = 1e9;
  for (int n = 0; n < 400; ++n) {
    bodies.advance(dt, {});
    for (const glm::dvec3& p : bodies.particles(0)) lowest = std::min(lowest, p.z);
  }
  const double inset = body_layer_inset(s.particle_radius);
  EXPECT_GE(lowest, inset - 1e-9) << "the layer stays its inset above the floor, the mesh on it";
  // At rest: its speed below 2 % of what one step's gravity adds (0.049 m/s).
  EXPECT_LT(glm::length(bodies.state(0).velocity), 1e-3)
      << bodies.state(0).velocity.x << " " << bodies.state(0).velocity.y << " " << bodies.state(0).velocity.z << " w "
      << bodies.state(0).angular_velocity.x << " " << bodies.state(0).angular_velocity.y << " "
      << bodies.state(0).angular_velocity.z;
  double bottom = 1e9;
  for (const glm::dvec3& p : bodies.particles(0)) bottom = std::min(bottom, p.z);
  EXPECT_NEAR(bottom, inset, 1e-6);
}

TEST(RigidBodies, ABodyThrownAtAWallDoesNotPassIt) {
  nlohmann::json body = box_body(0.5, 0.5, 0.6, 0.2, true);
  body["velocity"] = {8.0, 0.0, 0.0};
  body["angular_velocity"] = {0.0, 3.0, 5.0};
  const Scene s = test::parse_in_scenes(corner_pool(1.2, body));
  RigidBodies bodies(s, sample_scene(s));
  for (int n = 0; n < 300; ++n) {
    bodies.advance(0.005, {});
    for (const glm::dvec3& p : bodies.vertices(0)) {
      for (int a = 0; a < 3; ++a) {
        ASSERT_GE(p[a], s.container.min[a] - 1e-9) << "step " << n;
        ASSERT_LE(p[a], s.container.max[a] + 1e-9) << "step " << n;
      }
    }
  }
}

TEST(RigidBodies, TorqueFreeSpinKeepsItsAxisAndRate) {
  nlohmann::json body = box_body(0.5, 0.5, 0.5, 0.2, true);
  body["angular_velocity"] = {0.0, 0.0, 2.0};
  nlohmann::json j = corner_pool(1.0, body);
  j["gravity"] = {0, 0, 0};
  const Scene s = test::parse_in_scenes(j);
  RigidBodies bodies(s, sample_scene(s));
  for (int n = 0; n < 100; ++n) bodies.advance(0.005, {});
  EXPECT_NEAR(glm::length(bodies.state(0).angular_velocity - glm::dvec3(0, 0, 2)), 0.0, 1e-12);
  EXPECT_NEAR(roll_pitch_yaw_degrees(bodies.state(0).orientation).z, glm::degrees(2.0 * 0.5), 0.01);
}

}  // namespace
}  // namespace dfpbf
