// Every engine phase equals the independent double-precision reference on fresh random inputs:
// a jittered, slightly compressed lattice with random velocities inside a box of boundary
// particles. Both see bit-equal inputs; errors are relative to the largest reference value.
#include "engine_test_support.h"
#include "reference/reference_solver.h"

#include <glm/geometric.hpp>

#include <gtest/gtest.h>
#include <tuple>

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <random>

using namespace dfpbf;

namespace {

struct PhaseCase {
  std::string method;
  KernelKind kernel;
  double scorr_k;
  const char* name;
  bool moving_boundary = false;  // random boundary velocities before the velocity phases
};

double relative_error(const std::vector<double>& engine, const std::vector<double>& ref) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    num = std::max(num, std::abs(engine[i] - ref[i]));
    den = std::max(den, std::abs(ref[i]));
  }
  return den > 0.0 ? num / den : num;
}

double relative_error(const std::vector<glm::dvec3>& engine, const std::vector<glm::dvec3>& ref) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const glm::dvec3 d = engine[i] - ref[i];
    num = std::max(num, std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
    den = std::max(den, std::sqrt(ref[i].x * ref[i].x + ref[i].y * ref[i].y + ref[i].z * ref[i].z));
  }
  return den > 0.0 ? num / den : num;
}

// Engine arrays are in grid order; put them back into initial order through the ids.
template <class T, class U>
std::vector<U> by_id(const std::vector<T>& values, const std::vector<uint32_t>& ids, U (*convert)(const T&)) {
  std::vector<U> out(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) out[ids[k]] = convert(values[k]);
  return out;
}
double to_double(const float& f) { return f; }
glm::dvec3 to_dvec(const Vec3& v) { return glm::dvec3(v.x, v.y, v.z); }

std::vector<glm::dvec3> difference(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  std::vector<glm::dvec3> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

class EnginePhasesVsReference : public ::testing::TestWithParam<PhaseCase> {};

// The same neighbours particle by particle, but for pairs whose distance lies within rounding of
// h: the engine decides in float, the reference in double, and random inputs put a pair there
// now and then (seed 507561443 did: 46 against 45).
void expect_same_neighbour_sets(const CpuBackend& eng, reference::ReferenceSolver& ref, const Scene& scene) {
  const std::size_t n = eng.ids().size();
  const auto& ids = eng.ids();
  const double h2 = scene.support_radius() * scene.support_radius();
  const auto ambiguous = [&](const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 d = a - b;
    return std::abs(glm::dot(d, d) - h2) < 1e-5 * h2;
  };
  const auto& xr = ref.predicted_positions();
  const auto& fo = eng.fluid_neighbour_offsets();
  const auto& fi = eng.fluid_neighbour_indices();
  const auto& bo = eng.boundary_neighbour_offsets();
  for (std::size_t k = 0; k < n; ++k) {
    const uint32_t id = ids[k];
    std::vector<int> engine_set;
    for (uint32_t e = fo[k]; e < fo[k + 1]; ++e) engine_set.push_back(static_cast<int>(ids[fi[e]]));
    std::vector<int> ref_set = ref.fluid_neighbours()[id];
    std::sort(engine_set.begin(), engine_set.end());
    std::sort(ref_set.begin(), ref_set.end());
    std::vector<int> differ;
    std::set_symmetric_difference(engine_set.begin(), engine_set.end(), ref_set.begin(), ref_set.end(),
                                  std::back_inserter(differ));
    for (int j : differ) ASSERT_TRUE(ambiguous(xr[id], xr[static_cast<std::size_t>(j)])) << "particles " << id << ", " << j;
    // Boundary rows index the engine's own (sorted) boundary order: compare their lengths, up
    // to the boundary particles within rounding of h.
    int near_h = 0;
    for (const glm::dvec3& b : ref.boundary_positions()) near_h += ambiguous(xr[id], b);
    const long engine_count = static_cast<long>(bo[k + 1] - bo[k]);
    const long ref_count = static_cast<long>(ref.boundary_neighbours()[id].size());
    ASSERT_LE(std::abs(engine_count - ref_count), near_h) << "particle " << id;
  }
}

// The reference's index of each of the engine's boundary particles (they are the same points).
std::vector<int> reference_boundary_index(const CpuBackend& eng, const reference::ReferenceSolver& ref) {
  std::map<std::tuple<double, double, double>, int> index;
  const auto& rb = ref.boundary_positions();
  for (std::size_t b = 0; b < rb.size(); ++b) index[{rb[b].x, rb[b].y, rb[b].z}] = static_cast<int>(b);
  std::vector<int> out;
  for (const Vec3& p : eng.boundary_positions()) {
    const auto found = index.find({p.x, p.y, p.z});
    out.push_back(found == index.end() ? -1 : found->second);
  }
  return out;
}

// From here on both use the engine's sets (in the reference's indices, sorted as its own): a pair
// within rounding of h that only one of them has would count once the corrections move it closer
// (seed 2413670114: one boundary pair, a density 1e-4 apart two iterations later).
void give_reference_the_engine_sets(const CpuBackend& eng, reference::ReferenceSolver& ref) {
  const std::size_t n = eng.ids().size();
  const auto& ids = eng.ids();
  const auto& fo = eng.fluid_neighbour_offsets();
  const auto& fi = eng.fluid_neighbour_indices();
  const auto& bo = eng.boundary_neighbour_offsets();
  const auto& bi = eng.boundary_neighbour_indices();
  const std::vector<int> boundary_index = reference_boundary_index(eng, ref);
  std::vector<std::vector<int>> nf(n), nb(n);
  for (std::size_t k = 0; k < n; ++k) {
    const uint32_t id = ids[k];
    for (uint32_t e = fo[k]; e < fo[k + 1]; ++e) nf[id].push_back(static_cast<int>(ids[fi[e]]));
    for (uint32_t e = bo[k]; e < bo[k + 1]; ++e) {
      ASSERT_GE(boundary_index[bi[e]], 0) << "an engine boundary particle the reference does not have";
      nb[id].push_back(boundary_index[bi[e]]);
    }
    std::sort(nf[id].begin(), nf[id].end());
    std::sort(nb[id].begin(), nb[id].end());
  }
  ref.set_neighbours(std::move(nf), std::move(nb));
}

// Three density iterations: density, lambda, the position correction and the error.
void expect_density_iterations_match(CpuBackend& eng, reference::ReferenceSolver& ref, const Scene& scene) {
  const auto& ids = eng.ids();
  for (int it = 0; it < 3; ++it) {
    const std::vector<glm::dvec3> before = ref.predicted_positions();
    const DensityIterationResult e = eng.density_iteration(test::density_params_of(scene, static_cast<float>(scene.solver.omega)));
    const double err_ref = ref.density_iteration();
    const auto rho = by_id(eng.densities(), ids, to_double);
    EXPECT_LT(relative_error(rho, ref.densities()), 1e-5) << "density, iteration " << it;
    EXPECT_LT(relative_error(by_id(eng.lambdas(), ids, to_double), ref.lambdas()), 2e-4) << "lambda, iteration " << it;
    EXPECT_NEAR(e.error, err_ref, 1e-4 * std::abs(err_ref) + 1e-7) << "density error, iteration " << it;
    const auto xe = by_id(eng.predicted_positions(), ids, to_dvec);
    EXPECT_LT(relative_error(difference(xe, before), difference(ref.predicted_positions(), before)), 2e-3)
        << "position correction, iteration " << it;
    // Keep both on exactly the same positions for the next phase.
    ref.predicted_positions() = by_id(eng.predicted_positions(), ids, to_dvec);
  }
}

// The boundary moves (backend.h, BoundarySet): the same random velocity for each boundary
// particle in both, so that the velocity solver's boundary term v_i - v_b is checked too.
void give_both_boundary_velocities(CpuBackend& eng, reference::ReferenceSolver& ref, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  BoundarySet moved = eng.boundary();
  const std::vector<int> index = reference_boundary_index(eng, ref);
  ref.boundary_velocities().assign(ref.boundary_positions().size(), glm::dvec3(0.0));
  for (std::size_t b = 0; b < moved.v.size(); ++b) {
    moved.v[b] = Vec3{u(rng), u(rng), u(rng)};
    ASSERT_GE(index[b], 0);
    ref.boundary_velocities()[static_cast<std::size_t>(index[b])] = glm::dvec3(moved.v[b].x, moved.v[b].y, moved.v[b].z);
  }
  moved.moving = true;
  eng.set_boundary(moved);
}

// Step 5, step 6 and three iterations of Algorithm A2.
void expect_velocity_phases_match(CpuBackend& eng, reference::ReferenceSolver& ref, const Scene& scene, float dt) {
  const auto& ids = eng.ids();
  eng.update_velocities(dt);
  ref.update_velocities();
  EXPECT_LT(relative_error(by_id(eng.velocities(), ids, to_dvec), ref.velocities()), 1e-4) << "velocity update";
  ref.velocities() = by_id(eng.velocities(), ids, to_dvec);

  const std::vector<glm::dvec3> v_before = ref.velocities();
  eng.apply_viscosity(dt, static_cast<float>(scene.solver.viscosity));
  ref.apply_viscosity();
  EXPECT_LT(relative_error(difference(by_id(eng.velocities(), ids, to_dvec), v_before),
                           difference(ref.velocities(), v_before)), 1e-4) << "viscosity";
  ref.velocities() = by_id(eng.velocities(), ids, to_dvec);

  for (int it = 0; it < 3; ++it) {
    const std::vector<glm::dvec3> before = ref.velocities();
    const double e = eng.velocity_iteration(dt, static_cast<float>(scene.solver.omega));
    const double err_ref = ref.velocity_iteration();
    EXPECT_LT(relative_error(by_id(eng.divergences(), ids, to_double), ref.divergence()), 1e-4)
        << "divergence, iteration " << it;
    EXPECT_NEAR(e, err_ref, 1e-4 * std::abs(err_ref) + 1e-9) << "divergence error, iteration " << it;
    EXPECT_LT(relative_error(difference(by_id(eng.velocities(), ids, to_dvec), before),
                             difference(ref.velocities(), before)), 2e-3) << "velocity correction, iteration " << it;
    ref.velocities() = by_id(eng.velocities(), ids, to_dvec);
  }
}

TEST_P(EnginePhasesVsReference, EveryPhaseMatches) {
  const PhaseCase pc = GetParam();
  Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0.0, 0.0, 0.0}, {0.6, 0.5, 0.5}, 0.025, pc.method);
  scene.solver.kernel = pc.kernel;
  scene.solver.viscosity = 0.01;
  scene.solver.scorr_k = pc.scorr_k;
  scene.solver.omega = 0.1;
  const float dt = 0.005f;

  // Fresh random inputs every run of the test: the seed comes from the clock, and is printed.
  // DFPBF_TEST_SEED repeats a failing case.
  const unsigned seed = std::getenv("DFPBF_TEST_SEED") ? static_cast<unsigned>(std::strtoul(std::getenv("DFPBF_TEST_SEED"), nullptr, 10))
                                                       : static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  const InitialState st = test::random_compressed_state(scene, seed);
  const std::size_t n = st.fluid_positions.size();
  ASSERT_GT(n, 500u);

  auto eng = test::make_cpu_backend(scene, st);
  reference::ReferenceSolver ref(scene, st);
  ref.set_dt(dt);
  test::give_both_the_same_prediction(*eng, ref, dt);

  ASSERT_FALSE(eng->build_neighbourhoods().found);
  ref.find_neighbours();
  expect_same_neighbour_sets(*eng, ref, scene);
  give_reference_the_engine_sets(*eng, ref);
  if (HasFatalFailure()) return;

  eng->compute_alpha(test::alpha_epsilon_of(scene));
  ref.compute_alpha();
  EXPECT_LT(relative_error(by_id(eng->alphas(), eng->ids(), to_double), ref.alphas()), 1e-5) << "alpha";
  expect_density_iterations_match(*eng, ref, scene);
  if (reference::reference_method(pc.method).alpha_every_iteration) return;  // the PBF family has no velocity phases of its own
  if (pc.moving_boundary) give_both_boundary_velocities(*eng, ref, seed);
  expect_velocity_phases_match(*eng, ref, scene, dt);
}

INSTANTIATE_TEST_SUITE_P(
    Engine, EnginePhasesVsReference,
    ::testing::Values(PhaseCase{"rdfpbf", KernelKind::cubic, 0.0, "rdfpbf_cubic"},
                      PhaseCase{"dfpbf", KernelKind::poly6_spiky, 0.0, "dfpbf_poly6_spiky"},
                      PhaseCase{"rdfpbf", KernelKind::cubic, 0.0, "rdfpbf_cubic_moving_boundary", true},
                      PhaseCase{"pbf", KernelKind::poly6_spiky, 0.1, "pbf_poly6_spiky_scorr"},
                      PhaseCase{"rpbf", KernelKind::cubic, 0.0, "rpbf_cubic"},
                      PhaseCase{"pbf_equality", KernelKind::cubic, 0.1, "pbf_equality_cubic_scorr"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(EngineVolumes, FluidAndBoundaryVolumesMatchReference) {
  const double r = 0.025;
  const Scene scene = test::box_scene({0.5, 0.4, 0.3}, {0.0, 0.0, 0.0}, {0.25, 0.4, 0.3}, r, "rdfpbf");
  InitialState st = sample_scene(scene);
  test::round_to_float(st.fluid_positions);
  test::round_to_float(st.boundary_positions);
  auto eng = test::make_cpu_backend(scene, st);
  reference::ReferenceSolver ref(scene, st);
  EXPECT_NEAR(make_engine_config(scene).fluid_volume, ref.fluid_volume(), 1e-6 * ref.fluid_volume());
  // Boundary particles are sorted once in the engine: match them by their exact position.
  std::map<std::tuple<float, float, float>, double> ref_volume;
  for (std::size_t b = 0; b < ref.boundary_positions().size(); ++b) {
    const glm::dvec3 p = ref.boundary_positions()[b];
    ref_volume[{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}] = ref.boundary_volumes()[b];
  }
  ASSERT_EQ(ref_volume.size(), eng->boundary_positions().size());
  double worst = 0.0;
  for (std::size_t b = 0; b < eng->boundary_positions().size(); ++b) {
    const Vec3 p = eng->boundary_positions()[b];
    const double want = ref_volume.at({p.x, p.y, p.z});
    worst = std::max(worst, std::abs(eng->boundary_volumes()[b] - want) / want);
  }
  EXPECT_LT(worst, 1e-5);
}

}  // namespace

namespace {

// The warm start (docs/physics.md, step 4.0): a second "step" starts from the multipliers the
// first one summed, none below the floor of solver.warm_start_cap. Its correction, and the
// iterations after it with their give-back of carried pushes, must match the reference.
// One warm-started run of two steps with the given cap; `largest` is the largest warm-start move
// (a void function: the ASSERTs return).
void expect_warm_start_matches_reference(double cap, unsigned seed, double& largest) {
  SCOPED_TRACE("warm_start_cap " + std::to_string(cap));
  const double r = 0.025;
  Scene scene = test::box_scene({0.6, 0.5, 0.5}, {0.0, 0.0, 0.0}, {0.6, 0.5, 0.5}, r, "rdfpbf");
  scene.solver.omega = 0.1;
  scene.solver.warm_start = 1.0;
  scene.solver.warm_start_cap = cap;
  const float omega = 0.1f;
  const InitialState st = test::random_compressed_state(scene, seed);
  const std::size_t n = st.fluid_positions.size();
  auto eng = test::make_cpu_backend(scene, st);
  reference::ReferenceSolver ref(scene, st);
  ref.set_dt(0.005);
  eng->predicted_positions() = eng->positions();
  ref.predicted_positions() = test::to_dvec3s(eng->positions());

  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> shift(-0.1f * static_cast<float>(r), 0.1f * static_cast<float>(r));
  largest = 0.0;
  for (int step = 0; step < 2; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    ASSERT_FALSE(eng->build_neighbourhoods().found);
    ref.find_neighbours();
    eng->compute_alpha(test::alpha_epsilon_of(scene));
    ref.compute_alpha();
    const auto& ids = eng->ids();
    const std::vector<glm::dvec3> before = ref.predicted_positions();
    eng->start_density_solve(omega);
    ref.start_density_solve();
    const auto xe = by_id(eng->predicted_positions(), ids, to_dvec);
    if (step == 0) {
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(xe[i], before[i]) << "nothing is carried into the first step";
    } else {
      const auto de = difference(xe, before), dr = difference(ref.predicted_positions(), before);
      for (const auto& d : dr) largest = std::max(largest, glm::length(d));
      EXPECT_GT(largest, 1e-3 * r) << "the carried multipliers should move particles";
      EXPECT_LT(relative_error(de, dr), 2e-3) << "warm-start correction";
    }
    ref.predicted_positions() = xe;
    int released = 0;
    for (int it = 0; it < 4; ++it) {
      eng->density_iteration(test::density_params_of(scene, omega));
      ref.density_iteration();
      const auto le = by_id(eng->lambdas(), ids, to_double);
      EXPECT_LT(relative_error(le, ref.lambdas()), 2e-4) << "lambda, iteration " << it;
      for (std::size_t i = 0; i < n; ++i) released += ref.lambdas()[i] > 0.0;  // only a give-back is positive
      ref.predicted_positions() = by_id(eng->predicted_positions(), ids, to_dvec);
    }
    if (step == 1) {
      EXPECT_GT(released, 0) << "some carried pushes should be given back";
    }
    // The next step's start: every particle moved a little, as a new prediction would.
    for (Vec3& p : eng->predicted_positions()) p = p + Vec3{shift(rng), shift(rng), shift(rng)};
    std::vector<glm::dvec3> moved(n);
    for (std::size_t k = 0; k < n; ++k) moved[eng->ids()[k]] = to_dvec(eng->predicted_positions()[k]);
    ref.predicted_positions() = moved;
  }
}

}  // namespace

// The cap binds: the random compression puts carried multipliers above that of a 0.2 %
// compression, and the floor must shorten the warm start's largest move, in both.
TEST(EngineWarmStart, MatchesReference) {
  const unsigned seed = static_cast<unsigned>(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  double uncapped = 0.0, capped = 0.0;
  expect_warm_start_matches_reference(0.0, seed, uncapped);
  expect_warm_start_matches_reference(0.002, seed, capped);
  EXPECT_LT(capped, 0.9 * uncapped) << "the cap should bind";
}
