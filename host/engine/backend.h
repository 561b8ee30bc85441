// The phases of one step as a backend runs them. The driver (simulation.h) sequences them and
// applies the stop rules once for every backend; a backend only runs each phase over its
// particles. Host code sees no CUDA types through this header.
#pragma once

#include "cuda/core/kernel_time.cuh"
#include "cuda/core/vec3.cuh"
#include "cuda/physics/container_clamp.cuh"
#include "cuda/physics/density_constraint.cuh"
#include "cuda/physics/diffuse_particles.cuh"
#include "cuda/physics/grid_cell.cuh"
#include "cuda/physics/rigid_pose.cuh"
#include "cuda/physics/sph_kernel.cuh"
#include "cuda/physics/stop_rule.cuh"
#include "cuda/physics/wind_field.cuh"
#include "engine/body_surfaces.h"
#include "engine/step_report.h"

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace dfpbf {

// Everything fixed for a run, in the engine's own float terms (built from the Scene).
struct EngineConfig {
  SphKernel kernel;
  float particle_radius;
  float fluid_volume;       // V of eq. (5)
  float lattice_d0;         // D0: the constraint-gradient denominator inside the resting lattice
  float boundary_volume_scale;  // gamma in V_b = gamma / sum_k W_bk (docs/physics.md)
  float particle_mass;      // rho0 V, kg: the fluid's impulse on the bodies
  Vec3 gravity;
  Vec3 container_min, container_max;
  float domain_margin;      // fluid outside the container grown by this has escaped
  GridGeometry grid;        // the solver grid (make_solver_grid): cells of h over the container
  ContainerClamp clamp;     // collision response with the container walls (prediction included)
  float max_correction;     // the density solver's trust region, m (correction_bound.cuh); 0: none
  float warm_start;         // theta: share of the last step's density multipliers carried over
  float warm_start_floor;   // the lowest carried multiplier (the largest push): -cap / D0; -inf: no cap
  // Chebyshev acceleration of the density solver (chebyshev.cuh): rho of Wang's weights, 0 off.
  float chebyshev_rho = 0.0f;
  int chebyshev_delay = 2;
  bool chebyshev_restart = true;  // restart where the error grows or the trust region bites (chebyshev_advance)
  float chebyshev_hold_error = 0.0f;  // the adaptive start's error (kChebyshevHoldFactor eta), 0 off
  // The coarse correction before the density solve (coarse_pressure.cuh): red-black projected SOR
  // sweeps of its pressure problem (0: off) and their relaxation factor.
  int coarse_sweeps = 0;
  float coarse_omega = 1.8f;
  // Sum the solvers' multipliers as applied, so that take_body_impulses() can give the fluid's
  // impulse on each body (boundary_reaction.cuh). Off: no extra buffers and no extra work.
  bool collect_body_forces = false;
  // The body clamp (body_clamp.cuh, docs/physics.md step 4.7): fluid centres kept this far out
  // of the rigid bodies' mesh faces, m; 0 switches it off (no bodies, or boundary.clamp off).
  float body_clamp_margin = 0.0f;
};

// The fluid's state to start from, in the engine's floats (index = particle id).
struct FluidState {
  std::vector<Vec3> x, v;  // v may be empty: at rest
};

// The boundary particles as both backends hold them: in grid order, with their Akinci volumes
// and the grid's cell ranges, prepared once in one place (boundary_set.h) and handed to the
// backend whole. Static container and moving bodies are the same thing with other velocities.
struct BoundarySet {
  std::vector<Vec3> x;
  std::vector<Vec3> v;
  std::vector<float> volume;
  std::vector<uint32_t> body;        // the body each particle belongs to; 0 is the container
  // The bodies' meshes for the body clamp (body_surfaces.h); null or empty: no clamp. Shared, as
  // it stays the same while the bodies move.
  std::shared_ptr<const BodySurfaces> surfaces;
  std::vector<uint32_t> cell_start;  // cell_count() + 1 entries
  uint32_t body_count = 1;
  bool moving = false;               // some v != 0: the velocity solver reads v
};

// The fluid's force on one body over a step (impulse / dt), and its torque about the origin.
struct BodyForce {
  double force[3] = {0.0, 0.0, 0.0};   // N
  double torque[3] = {0.0, 0.0, 0.0};  // N m
};

// The fluid's impulse on one body over a step, and its moment about the origin.
struct BodyImpulse {
  double impulse[3] = {0.0, 0.0, 0.0};  // N s
  double moment[3] = {0.0, 0.0, 0.0};   // N m s
};

// What a method's density solve asks of the backend (methods/step_phases.h builds it).
struct DensityParams {
  float omega;              // relaxation of eq. (13)
  float epsilon;            // the alpha denominator's regulariser (eq. 11), absolute
  bool inequality;          // the constraint clamped at zero (else pbf_equality's equality)
  bool recompute_alpha;     // the PBF family recomputes the gradient denominator every iteration
  // s_corr (the PBF family; k = 0 switches it off): k is Macklin's k times |alpha| of a particle
  // inside the resting lattice, 1 / (D0 + epsilon), so that s_corr is in the units of lambda.
  TensileCorrection scorr;
};

struct DensityIterationResult {
  double error;        // mean of max(C_i, 0)
  double max_density;  // max rho_i / rho0
};

// DFSPH's two solvers ([BK17] Algorithms 2 and 3).
enum class DfsphSolver { divergence, density };

// A whole solve: how many iterations ran and the last one's measurements.
struct SolveResult {
  int iterations = 0;
  double error = 0.0;
  double max_density = 1.0;  // density solver only
};

// A particle that went wrong: NaN/inf, or outside the domain.
struct ParticleFault {
  bool found = false;
  bool not_finite = false;
  uint32_t id = 0;     // the particle's index in the initial state
  Vec3 position{0, 0, 0};
  Vec3 velocity{0, 0, 0};
};

struct FinishResult {
  double velocity_max;
  ParticleFault fault;
};

// What the density solver's trust region (correction_bound.cuh) did in one step: how many
// particle corrections it shortened, summed over the iterations, and the particle with the lowest
// grid index among them, as it stood at the end of the step (its density and alpha are those of
// the last density iteration), for the run's log.
struct BoundReport {
  uint32_t count = 0;
  uint32_t id = 0;  // the particle's index in the initial state
  Vec3 position{0, 0, 0};
  float density_ratio = 0.0f;
  float alpha = 0.0f;
  uint32_t fluid_neighbours = 0;
  uint32_t boundary_neighbours = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual uint32_t fluid_count() const = 0;
  virtual uint32_t boundary_count() const = 0;

  // Step 1: v += dt g, x* = x + dt v.
  virtual void predict(float dt) = 0;
  // Step 2: sort into grid order and build the neighbour sets at x*. Returns a fault if a
  // particle lies outside the grid (it has escaped).
  virtual ParticleFault build_neighbourhoods() = 0;
  // Step 3, eq. (11) with the given epsilon.
  virtual void compute_alpha(float epsilon) = 0;
  // Before step 4: carry theta times the last step's summed density multipliers into this step
  // and, when theta > 0, apply their correction once (docs/physics.md, warm start). With
  // theta = 0 it only clears the sums, and the solver is the paper's.
  virtual void start_density_solve(float omega) = 0;
  // Before step 4's iterations, where config.coarse_sweeps > 0: the coarse correction
  // (coarse_pressure.cuh, docs/physics.md "The coarse correction"), one smooth move of every
  // particle down the pressure of the cells' density error. Returns the move's scale (0: none).
  virtual double coarse_density_correction() {
    throw std::runtime_error("solver.coarse_correction: the " + name() + " backend has no coarse correction");
  }
  // Step 4, one iteration (4.1-4.6), with the Chebyshev extrapolation where config.chebyshev_rho
  // is set (its weights count the iterations since start_density_solve()).
  virtual DensityIterationResult density_iteration(const DensityParams& p) = 0;
  // Step 4.7, after the density solve: x* moved out of the rigid bodies, x with it so that the
  // velocity of step 5 keeps all but its approach to the surface (body_clamp.cuh); does nothing
  // where config.body_clamp_margin is 0 or the boundary set has no surfaces.
  virtual void clamp_to_bodies(float dt) = 0;
  // Step 5.
  virtual void update_velocities(float dt) = 0;
  // Step 6.
  virtual void apply_viscosity(float dt, float nu) = 0;
  // Step 7, the wind (Algorithm A3 lines 4-8): v += Delta v_wind at x*, with the densities of the
  // last density iteration.
  virtual void apply_wind(const WindStep& wind) = 0;
  // Step 8, one iteration (8.1-8.5); returns err^v.
  virtual double velocity_iteration(float dt, float omega) = 0;
  // Steps 4 and 8 whole, under the stop rule. These loops call the one-iteration functions; a
  // backend may run them without waiting for each error (the CUDA backend decides on the device)
  // but must give the same iterations.
  virtual SolveResult density_solve(const DensityParams& p, const StopRule& rule) {
    SolveResult r;
    DensityIterationResult d{0.0, 1.0};
    do {
      d = density_iteration(p);
      ++r.iterations;
    } while (keep_iterating(rule, d.error, r.iterations, d.max_density - 1.0));
    r.error = d.error;
    r.max_density = d.max_density;
    return r;
  }
  virtual SolveResult velocity_solve(float dt, float omega, const StopRule& rule) {
    SolveResult r;
    do {
      r.error = velocity_iteration(dt, omega);
      ++r.iterations;
    } while (keep_iterating(rule, r.error, r.iterations));
    return r;
  }
  // DFSPH ([BK17], methods/dfsph_method.cpp, docs/physics.md "DFSPH"). Its solvers change v at
  // the step's positions x* (= x, with the neighbour sets built there) and keep their summed
  // multipliers from step to step for the warm start.
  // rho_i / rho0 and the factor alpha_i ([BK17] eq. 11, the engine's eq. 11 with epsilon) at x*.
  virtual void compute_density_and_alpha(float epsilon) = 0;
  // v += dt g, and x* = x + dt v (kept inside the container: advect_position()).
  virtual void accelerate(float dt) = 0;
  virtual void advect(float dt) = 0;
  // The warm start of one solver: the share `carry` of its last summed multipliers where it acts
  // now, applied as an iteration's correction is (times 1 + omega), the new sum starting there.
  virtual void dfsph_start(DfsphSolver which, float dt, float carry, float omega) = 0;
  // One iteration of Algorithm 3 (density: returns the mean predicted compression and the
  // largest rho* / rho0) or of Algorithm 2 (divergence: dt times the mean of max(C^v, 0), as
  // err^v; max_density 1); then its correction, v += (1 + omega) (1 / dt or 1) dv.
  virtual DensityIterationResult dfsph_iteration(DfsphSolver which, float dt, float omega) = 0;
  virtual SolveResult dfsph_solve(DfsphSolver which, float dt, float omega, const StopRule& rule) {
    SolveResult r;
    DensityIterationResult d{0.0, 1.0};
    do {
      d = dfsph_iteration(which, dt, omega);
      ++r.iterations;
    } while (keep_iterating(rule, d.error, r.iterations, d.max_density - 1.0));
    r.error = d.error;
    r.max_density = d.max_density;
    return r;
  }
  // Where config.collect_body_forces: adds this (sub-)step's impulse of the fluid on each body
  // (boundary_reaction.cuh), from the multipliers summed since the last call, and clears the sums.
  // Call after the solvers and before finish_step(), with the (sub-)step's dt.
  virtual void accumulate_body_impulses(float dt) = 0;
  // The impulses accumulated since the last call, one a body; empty where not collected.
  virtual std::vector<BodyImpulse> take_body_impulses() = 0;
  // The boundary moved (an update hook, simulation.h): take its new positions and velocities;
  // the next build_neighbourhoods() sees them. The set comes from prepare_boundary().
  virtual void set_boundary(const BoundarySet& boundary) = 0;
  // Rigid bodies: one pose a body (poses.size() == the set's body_count): every boundary particle
  // of the set last given to set_boundary() moves as its body's pose says, and the set is sorted
  // into the grid again; volumes stay (docs/physics.md, "Rigid bodies": a body's volumes count its
  // own particles only). The next build_neighbourhoods() sees the new set. Throws
  // std::runtime_error when a particle lies outside the grid.
  virtual void set_body_poses(const std::vector<BodyPose>& poses) = 0;
  // Step 9 and the checks.
  virtual FinishResult finish_step() = 0;
  // The trust region's work since the last call (call after finish_step()): the count always, the
  // first particle's details only with `with_particle` (on the GPU they cost a few small copies).
  virtual BoundReport take_bound_report(bool with_particle) = 0;
  virtual double max_speed() = 0;

  // Phase timing (host clocks on the CPU, events on a GPU).
  virtual void phase_begin(Phase p) = 0;
  virtual void phase_end(Phase p) = 0;
  // Milliseconds per phase since the last call.
  virtual std::array<double, kPhaseCount> take_phase_times() = 0;
  // Each kernel's time since the last call, in the order first launched, where the backend
  // times its kernels one by one (CUDA, DFPBF_CUDA_KERNEL_TIMES=1; waits for the device); else empty.
  virtual std::vector<KernelTime> take_kernel_times() { return {}; }

  // State, in the current (grid) order, with each particle's initial index.
  virtual void download(std::vector<Vec3>& x, std::vector<Vec3>& v, std::vector<uint32_t>& id) = 0;
  virtual void download_densities(std::vector<float>& density_ratio) = 0;
  // Benchmarks: the median time of `repeats` bare neighbour passes over the current grid (after
  // build_neighbourhoods), and the device memory the backend holds (0 on the CPU).
  virtual double time_bare_neighbour_pass(int repeats) = 0;
  virtual std::size_t device_bytes() const { return 0; }
  // The renderer's attributes straight into a device buffer (CUDA-GL sharing, no copy through
  // the host): x, y, z and |v| of every fluid particle, 4 floats each, into `capacity` float4
  // slots at device_float4 (a CUDA device pointer). Returns once they are written, or false,
  // writing nothing, where the state is not in device memory (the CPU backend): the caller then
  // uploads from download().
  virtual bool write_render_attributes(void* device_float4, std::size_t capacity) {
    (void)device_float4;
    (void)capacity;
    return false;
  }
  // Diffuse particles (spray, foam, bubbles; cuda/physics/diffuse_particles.cuh), for the water
  // style's frames: one step of them after a finished step (finish_step), from the fluid's state
  // and neighbour rows; they never act on the fluid. download_diffuse copies them out.
  virtual void update_diffuse(const DiffuseParams& p) = 0;
  virtual void download_diffuse(std::vector<DiffuseParticle>& particles) = 0;
  // The renderer's 4 floats of each diffuse particle (x, y, z, diffuse_kind_and_life) straight
  // into `capacity` float4 slots at device_float4 (CUDA-GL sharing); returns how many once
  // written, or -1, writing nothing, where they are not in device memory (the CPU backend) or
  // do not fit: the caller then uploads from download_diffuse().
  virtual long write_diffuse_attributes(void* device_float4, std::size_t capacity, float lifetime) {
    (void)device_float4;
    (void)capacity;
    (void)lifetime;
    return -1;
  }
  // The step's neighbour sets (compressed rows, grid order), for the tests.
  virtual void download_neighbour_lists(std::vector<uint32_t>& fluid_offsets, std::vector<uint32_t>& fluid_indices,
                                        std::vector<uint32_t>& boundary_offsets,
                                        std::vector<uint32_t>& boundary_indices) = 0;
};

}  // namespace dfpbf
