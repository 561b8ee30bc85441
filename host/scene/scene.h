// The scene description: everything a run needs to know, as read from a scene file
// (docs/scenes.md). It is the only thing the engine and the independent CPU reference share.
#pragma once

#include "scene/render_settings.h"
#include "scene/wind_settings.h"

#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace dfpbf {

// cubic: the cubic spline for both W and grad W. poly6_spiky: Poly6 for W, Spiky for grad W.
enum class KernelKind { cubic, poly6_spiky };

enum class TimeStepMode { fixed, cfl };

const char* to_string(KernelKind k);
const char* to_string(TimeStepMode m);

struct Box {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
};

struct FluidBlock {
  Box box;
  glm::dvec3 velocity{0.0};
};

// A rigid body (paper section 4.2; docs/scenes.md, "bodies"): a closed triangle mesh placed in the
// container, sampled by Poisson-disk sampling into one layer of boundary particles. A static body
// never moves (the lighthouse); a dynamic one moves with the fluid's force and torque on it, its
// weight and its contacts with the container and the static bodies (docs/physics.md, "Rigid
// bodies").
struct RigidBodySettings {
  std::string name;                   // for bodies.csv and the run's log; default "body<i>"
  std::string mesh;                   // the OBJ file as the scene writes it
  std::string mesh_path;              // the file to read: relative names from the scene file's folder
  glm::dvec3 position{0.0};           // translation of the mesh, m
  glm::dvec3 rotation{0.0};           // degrees about x, then y, then z (applied after scale)
  double scale = 1.0;                 // uniform scale of the mesh's coordinates
  bool dynamic = false;
  double density = 1000.0;            // kg/m^3 of the solid (dynamic bodies)
  glm::dvec3 velocity{0.0};           // initial velocity of the centre of mass, m/s
  glm::dvec3 angular_velocity{0.0};   // initial angular velocity, rad/s
  double friction = 0.5;              // Coulomb coefficient of its contacts
  int seed = 1;                       // of the surface sampling
  double spacing = 1.0;               // of its Poisson-disk samples, in particle radii
};

struct SolverSettings {
  // The time-step method by name (host/engine/method_registry.cpp lists them with their
  // defaults; the reference has a counterpart for each, host/reference/reference_methods.cpp).
  std::string method = "rdfpbf";
  double omega = 0.1;               // relaxation factor of eq. (13) and (21)
  double density_error = 1e-4;      // eta: mean of max(rho/rho0 - 1, 0) over fluid particles
  double divergence_error = 1e-3;   // eta_v: dt * mean of max(C^v, 0)
  int min_density_iterations = 1;
  int max_density_iterations = 100;
  int min_velocity_iterations = 1;
  int max_velocity_iterations = 100;
  // Added to the constraint-gradient denominator of alpha (eq. 11), in units of D0, the
  // denominator of a particle inside the resting lattice (docs/physics.md).
  double epsilon = 0.01;
  KernelKind kernel = KernelKind::cubic;
  double viscosity = 0.0;           // nu of eq. (6), m^2/s
  // PBF tensile-instability term of Macklin & Mueller (s_corr); k = 0 switches it off.
  double scorr_k = 0.0;
  double scorr_n = 4.0;
  double scorr_dq = 0.2;            // Delta q as a fraction of the support radius
  // Warm start of the density solver (docs/physics.md): the share theta of the last step's
  // summed density multipliers that this step starts from. 0 is the paper's solver.
  double warm_start = 0.0;
  double warm_start_cap = 0.02;
  // The density solver's trust region (docs/physics.md, "A step that cannot explode"): a
  // particle's correction in one iteration is at most this many particle radii; 0 is no bound.
  double max_correction = 0.5;
  // The density solver's second stop criterion (docs/physics.md, step 4): it goes on while the
  // largest rho_i / rho0 - 1 is above this as well as while the mean is above eta; 0 is the
  // paper's rule alone.
  double max_density_error = 0.03;
  // Chebyshev semi-iterative acceleration of the density solver's Jacobi iterations (Wang 2015;
  // docs/physics.md, "Chebyshev acceleration"): "none" is the paper's solver. rho is the
  // estimate of the Jacobi iteration's spectral radius, delay the plain iterations before it
  // starts; restart: plain iterations again where the error grows or the trust region bites.
  std::string acceleration = "none";
  double chebyshev_rho = 0.95;
  int chebyshev_delay = 2;
  bool chebyshev_restart = true;
  bool chebyshev_adaptive_start = true;
  // The coarse correction before the density iterations (docs/physics.md, "The coarse
  // correction"): a pressure problem on the neighbour grid's cells, solved by red-black
  // projected SOR sweeps with this relaxation factor.
  bool coarse_correction = false;
  int coarse_sweeps = 20;
  double coarse_omega = 1.8;
};

struct TimeSettings {
  TimeStepMode mode = TimeStepMode::fixed;
  double dt = 0.005;                // the fixed step, and the upper clamp of the CFL step
  double cfl_factor = 1.0;          // c in dt = c * 0.4 * 2r / v_max
  double dt_min = 1e-4;
  double duration = 1.0;            // seconds of simulated time; steps wins when > 0
  int steps = 0;
  // Sub-steps (docs/physics.md, step 0): a step is split into equal sub-steps so that
  // max|v| dt_sub <= max_courant * 2r, at most max_substeps. max_courant 0 switches them off.
  double max_courant = 1.0;
  int max_substeps = 16;
};

struct OutputSettings {
  int vtk_every = 0;                // write a VTK file every K steps; 0 = never
};

struct Scene {
  std::string name;
  std::string description;
  std::string source_path;          // the file it was read from, for messages
  double particle_radius = 0.025;   // r; lattice spacing 2r, support radius h = 4r
  double rest_density = 1000.0;
  glm::dvec3 gravity{0.0, 0.0, -9.81};
  Box container;                    // closed box lined with one layer of boundary particles
  // The container's boundary lattice spacing, in particle radii. 1.28 gives the paper's 34.8k
  // dam-break box 105,846 particles, its 106.2k (bench/RESULTS.md: the CPU step 5-8 % faster on
  // a quiet machine than at 1.0, and steadier on a busy one). Bodies: RigidBodySettings::spacing.
  double boundary_spacing = 1.28;
  // gamma in V_b = gamma / sum_k W_bk. Calibrated (the default): gamma such that a fluid particle
  // one lattice spacing from a flat wall, in a resting lattice, has exactly the rest density.
  bool boundary_volume_calibrated = true;
  double boundary_volume_scale = 1.0;  // used when not calibrated; 1 is plain Akinci et al. 2012
  // Keep predicted positions one radius inside the container after each density iteration.
  bool clamp_to_container = true;
  std::vector<FluidBlock> fluid_blocks;
  std::vector<RigidBodySettings> bodies;  // none unless the scene has a "bodies" array
  WindSettings wind;                // off unless the scene has a wind section
  SolverSettings solver;
  TimeSettings time;
  OutputSettings output;
  RenderSettings render;            // how frames look (the "render" section)

  double support_radius() const { return 4.0 * particle_radius; }
  double lattice_spacing() const { return 2.0 * particle_radius; }
  bool has_dynamic_bodies() const {
    for (const RigidBodySettings& b : bodies)
      if (b.dynamic) return true;
    return false;
  }
};

}  // namespace dfpbf
