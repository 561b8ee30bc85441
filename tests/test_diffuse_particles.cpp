// The water style's spray, foam and bubbles (cuda/physics/diffuse_particles.cuh) on the CPU
// backend: a resting layer makes none; a dam break makes them where its front hits the far wall
// and runs up it; the cap and the lifetime hold; a run repeats them exactly; the potentials
// respond to what they measure (a lone pair closing in traps air, one moving apart does not).
#include <gtest/gtest.h>

#include "cuda_test_support.h"
#include "engine/diffuse_params.h"
#include "engine_test_support.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace dfpbf;
using dfpbf::test::box_scene;
using dfpbf::test::make_simulation;

namespace {

// A small dam break: a 0.3 x 0.3 x 0.6 m column against the x = 0 wall of a 1.2 x 0.3 x 0.8 m box.
Scene small_dam_break(int cap = 20000, double lifetime = 2.0) {
  Scene s = box_scene({1.2, 0.3, 0.8}, {0, 0, 0}, {0.3, 0.3, 0.6}, 0.02, "rdfpbf");
  s.render.foam_max_particles = cap;
  s.render.foam_lifetime = lifetime;
  return s;
}

struct DiffuseRun {
  std::vector<std::size_t> count;    // after each step
  std::vector<DiffuseParticle> last;  // after the last step
};

DiffuseRun run_with_diffuse(Simulation& sim, const Scene& scene, int steps) {
  DiffuseRun out;
  for (int k = 0; k < steps; ++k) {
    const StepReport r = sim.step();
    sim.backend().update_diffuse(make_diffuse_params(scene, r.dt, r.step));
    sim.backend().download_diffuse(out.last);
    out.count.push_back(out.last.size());
  }
  return out;
}

DiffuseRun run_with_diffuse(const Scene& scene, int steps) {
  Simulation sim = make_simulation(scene);
  return run_with_diffuse(sim, scene, steps);
}

Vec3 mean_position(const std::vector<DiffuseParticle>& d) {
  Vec3 m{0, 0, 0};
  for (const DiffuseParticle& q : d) m += q.x;
  return d.empty() ? m : (1.0f / static_cast<float>(d.size())) * m;
}

}  // namespace

TEST(DiffuseParticles, RestingLayerMakesNone) {
  Scene s = box_scene({0.6, 0.4, 0.5}, {0, 0, 0}, {0.6, 0.4, 0.2}, 0.02, "rdfpbf");
  const DiffuseRun r = run_with_diffuse(s, 100);
  EXPECT_EQ(*std::max_element(r.count.begin(), r.count.end()), 0u);
}

TEST(DiffuseParticles, DamBreakMakesThemWhereTheFrontHitsTheFarWall) {
  // Short-lived (0.15 s), so that those present show where the water made them just before.
  const Scene s = small_dam_break(20000, 0.15);
  Simulation sim = make_simulation(s);
  std::vector<DiffuseParticle> d;
  std::vector<Vec3> x, v;
  std::vector<uint32_t> id;
  std::size_t near_before = 0, near_after = 0, all_after = 0;
  std::size_t kinds[3] = {0, 0, 0};
  for (int k = 0; k < 160; ++k) {
    const StepReport r = sim.step();
    sim.backend().update_diffuse(make_diffuse_params(s, r.dt, r.step));
    sim.backend().download_diffuse(d);
    sim.backend().download(x, v, id);
    float front = 0.0f;
    for (const Vec3& p : x) front = std::max(front, p.x);
    std::size_t near = 0;
    for (const DiffuseParticle& q : d) near += q.x.x > 1.0f ? 1 : 0;
    if (std::getenv("DFPBF_DIFFUSE_DEBUG") && k % 10 == 9)
      std::printf("step %d: front %.2f m, %zu diffuse, %zu beyond x = 1 m\n", k + 1, front, d.size(), near);
    if (front < 1.0f) near_before = std::max(near_before, near);
    if (front > 1.15f) {  // the front has hit the far wall
      near_after += near;
      all_after += d.size();
      for (const DiffuseParticle& q : d) ++kinds[q.kind];
    }
  }
  // Before the front is within 0.2 m of the far wall, nothing there; once it has hit and runs
  // up the wall, most of what the water makes is there.
  EXPECT_EQ(near_before, 0u);
  EXPECT_GT(near_after, 50u) << "too little foam at the far wall after the impact (summed over the steps)";
  EXPECT_GT(near_after, all_after / 2) << near_after << " of " << all_after << " beyond x = 1 m";
  // Every kind occurs: spray in the air, foam on the surface, bubbles inside.
  EXPECT_GT(kinds[kSpray], 0u);
  EXPECT_GT(kinds[kFoam], 0u);
  EXPECT_GT(kinds[kBubble], 0u);
}

TEST(DiffuseParticles, CapAndLifetimeHold) {
  // A small cap is reached and never passed.
  const DiffuseRun capped = run_with_diffuse(small_dam_break(8, 2.0), 160);
  EXPECT_EQ(*std::max_element(capped.count.begin(), capped.count.end()), 8u);
  // A short life: none lives past it. With emission switched off after 150 steps (rates 0),
  // all are gone within the lifetime (0.1 s = 20 steps).
  const Scene s = small_dam_break(20000, 0.1);
  Simulation sim = make_simulation(s);
  std::vector<DiffuseParticle> d;
  std::size_t most = 0;
  for (int k = 0; k < 190; ++k) {
    const StepReport r = sim.step();
    DiffuseParams p = make_diffuse_params(s, r.dt, r.step);
    if (k >= 150) p.rate_trapped_air = p.rate_wave_crest = 0.0f;
    sim.backend().update_diffuse(p);
    sim.backend().download_diffuse(d);
    most = std::max(most, d.size());
    for (const DiffuseParticle& q : d) ASSERT_LE(q.life, 0.1f) << "step " << k;
    if (k == 150 + 20) {
      EXPECT_EQ(d.size(), 0u) << "diffuse particles outlived their lifetime";
    }
  }
  EXPECT_GT(most, 0u);
}

TEST(DiffuseParticles, RunsRepeatBitForBit) {
  const DiffuseRun a = run_with_diffuse(small_dam_break(), 120);
  const DiffuseRun b = run_with_diffuse(small_dam_break(), 120);
  ASSERT_EQ(a.last.size(), b.last.size());
  ASSERT_GT(a.last.size(), 0u);
  for (std::size_t k = 0; k < a.last.size(); ++k) {
    // Every field, bit for bit: position, velocity, life and kind.
    EXPECT_EQ(std::memcmp(&a.last[k], &b.last[k], sizeof(DiffuseParticle)), 0) << "diffuse particle " << k;
  }
}

TEST(DiffusePotentials, ClosingPairTrapsAirAndAMovingApartOneDoesNot) {
  // Two fluid particles 1.5 r apart, rows by hand.
  const SphKernel k = make_sph_kernel(KernelType::cubic, 0.08f);
  const Vec3 x[2] = {{0, 0, 0}, {0.03f, 0, 0}};
  const uint32_t offsets[3] = {0, 1, 2}, indices[2] = {1, 0};
  const uint32_t boundary_offsets[3] = {0, 0, 0};
  const Neighbourhood nb{x, NeighbourList{offsets, indices}, nullptr, nullptr, nullptr,
                         NeighbourList{boundary_offsets, nullptr}, 1e-4f, k};
  const Vec3 normal[2] = {{0, 0, 0}, {0, 0, 0}};
  DiffuseParams p{};
  p.dt = 0.005f;
  p.trapped_air = {0.1f, 1.0f};
  p.wave_crest = {1.0f, 6.0f};
  p.energy = {0.0f, 1.0f};
  p.rate_trapped_air = 100.0f;
  const Vec3 closing[2] = {{2, 0, 0}, {-2, 0, 0}};
  const Vec3 parting[2] = {{-2, 0, 0}, {2, 0, 0}};
  EXPECT_GT(expected_emission(0, nb, closing, normal, p), 0.4f);
  EXPECT_EQ(expected_emission(0, nb, parting, normal, p), 0.0f);
  // At rest: no energy, nothing, whatever the other potentials.
  const Vec3 rest[2] = {{0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(expected_emission(0, nb, rest, normal, p), 0.0f);
}

// The CUDA backend makes them as the CPU backend does. The two fluids part at float rounding in
// a splashing flow and an emission count is a threshold of it, so the test compares what the
// eye sees: how many, where on average, and that the cap holds.
TEST(CudaDiffuse, MatchesTheCpuBackend) {
  REQUIRE_GPU();
  Scene s = small_dam_break();
  s.solver.min_density_iterations = s.solver.max_density_iterations = 6;
  s.solver.min_velocity_iterations = s.solver.max_velocity_iterations = 2;
  const InitialState st = sample_scene(s);
  Simulation gpu(s, test::make_gpu(s, st));
  Simulation cpu(s, test::make_cpu_backend(s, st));
  const DiffuseRun g = run_with_diffuse(gpu, s, 120), c = run_with_diffuse(cpu, s, 120);
  ASSERT_GT(c.last.size(), 10u);
  EXPECT_NEAR(static_cast<double>(g.last.size()), static_cast<double>(c.last.size()), 0.3 * c.last.size() + 3);
  const Vec3 mg = mean_position(g.last), mc = mean_position(c.last);
  EXPECT_LT(length(mg - mc), 0.08f) << "mean positions apart";
}

TEST(CudaDiffuse, CapHolds) {
  REQUIRE_GPU();
  const Scene s = small_dam_break(8, 2.0);
  const InitialState st = sample_scene(s);
  Simulation gpu(s, test::make_gpu(s, st));
  const DiffuseRun g = run_with_diffuse(gpu, s, 160);
  EXPECT_EQ(*std::max_element(g.count.begin(), g.count.end()), 8u);
}
