// The shipped scenes with bodies (issue 17): no fluid particle ever inside the lighthouse, the
// lifebuoy or the hull, checked every fifth step of the first 200. The single boundary layer
// alone lets particles through where the wave hits hard; the body clamp (docs/physics.md step
// 4.7) keeps them out. By default on the CPU at r = 0.04 m (about 20 s a scene on 2 cores);
// another backend or radius when asked:
//   DFPBF_BODY_SCENES=cpu:0.04   (backend, particle radius; "shipped" keeps the scene's)
//   DFPBF_BODY_SCENES=cuda:shipped   (reports skipped where no GPU is)
#include "cuda_test_support.h"
#include "engine_test_support.h"

#include "engine/rigid_bodies.h"
#include "scene/mesh_properties.h"
#include "scene/scene_loader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace dfpbf {
namespace {

// The body's mesh where it is now.
TriangleMesh posed_mesh(const RigidBodies& bodies, std::size_t k) {
  TriangleMesh m = bodies.sample(k).mesh;
  m.vertices = bodies.vertices(k);
  return m;
}

void expect_no_fluid_inside(const std::string& name, int steps) {
  const char* asked = std::getenv("DFPBF_BODY_SCENES");
  const char* how = asked && *asked ? asked : "cpu:0.04";
  const std::string h = how;
  const std::size_t colon = h.find(':');
  const std::string backend = h.substr(0, colon), radius = colon == std::string::npos ? "shipped" : h.substr(colon + 1);
  std::string why_no_gpu;
  if (backend == "cuda" && !test::gpu_usable(&why_no_gpu)) GTEST_SKIP() << "no usable GPU: " << why_no_gpu;
  std::vector<SceneOverride> overrides;
  if (radius != "shipped") overrides.push_back({"particle_radius", radius});
  const Scene s = load_scene(std::string(DFPBF_SOURCE_DIR) + "/scenes/" + name + ".json", overrides);
  const InitialState st = sample_scene(s);
  Simulation sim(s, make_backend(backend, s, st).backend);
  sim.attach_bodies(st);
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  long inside = 0;
  for (int n = 1; n <= steps; ++n) {
    sim.step();
    if (n % 5 != 0) continue;
    sim.backend().download(x, v, id);
    for (std::size_t k = 0; k < sim.bodies()->count(); ++k) {
      const TriangleMesh m = posed_mesh(*sim.bodies(), k);
      const MeshBounds b = mesh_bounds(m);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const glm::dvec3 p(x[i].x, x[i].y, x[i].z);
        if (p.x < b.min.x || p.y < b.min.y || p.z < b.min.z || p.x > b.max.x || p.y > b.max.y || p.z > b.max.z) continue;
        if (inside_mesh(m, p)) {
          if (inside < 3)
            ADD_FAILURE() << name << " step " << n << ": fluid particle " << id[i] << " inside "
                          << sim.bodies()->sample(k).name << " at (" << p.x << ", " << p.y << ", " << p.z << "), "
                          << distance_to_mesh(m, p) << " m deep";
          ++inside;
        }
      }
    }
  }
  std::printf("%s (%s, r = %g m, %d steps): %ld fluid particle samples inside a body\n", name.c_str(), how,
              s.particle_radius, steps, inside);
  EXPECT_EQ(inside, 0) << name;
}

TEST(BodyScenes, NoWaterEntersTheLighthouse) { expect_no_fluid_inside("lighthouse_wind_t6_pw075", 200); }
TEST(BodyScenes, NoWaterEntersTheLifebuoy) { expect_no_fluid_inside("lifebuoy_wind_x15_z8", 200); }
TEST(BodyScenes, NoWaterEntersTheHull) { expect_no_fluid_inside("boat_in_wind", 200); }

}  // namespace
}  // namespace dfpbf
