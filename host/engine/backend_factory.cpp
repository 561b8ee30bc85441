#include "engine/backend_factory.h"

#include "engine/body_surface_builder.h"
#include "engine/boundary_set.h"
#include "engine/cpu_backend.h"
#include "engine/cuda_backend.h"
#include "engine/device_query.h"
#include "engine/point_conversion.h"
#include "engine/simulation.h"

#include <stdexcept>

namespace dfpbf {

#if !defined(DFPBF_HAVE_CUDA)
GpuQuery query_gpus() {
  GpuQuery q;
  q.built_with_cuda = false;
  q.error = "this build has no CUDA parts (configured without a CUDA compiler)";
  return q;
}
#endif

BoundaryInput boundary_input(const EngineConfig& config, const InitialState& initial) {
  BoundaryInput in{to_vec3s(initial.boundary_positions), {}, initial.boundary_bodies, nullptr};
  if (config.body_clamp_margin > 0.0f && !initial.bodies.empty()) {
    std::vector<BodyMesh> meshes;
    for (std::size_t k = 0; k < initial.bodies.size(); ++k)
      meshes.push_back(BodyMesh{static_cast<uint32_t>(k + 1), &initial.bodies[k].mesh});
    in.surfaces = std::make_shared<const BodySurfaces>(build_body_surfaces(meshes, 2.0f * config.particle_radius));
  }
  return in;
}

namespace {
FluidState fluid_state(const InitialState& initial) {
  return FluidState{to_vec3s(initial.fluid_positions), to_vec3s(initial.fluid_velocities)};
}

BoundarySet container_boundary(const EngineConfig& config, const InitialState& initial) {
  return prepare_boundary(config, boundary_input(config, initial));
}

std::unique_ptr<Backend> make_cpu(const Scene& scene, const InitialState& initial) {
  const EngineConfig config = make_engine_config(scene);
  return std::make_unique<CpuBackend>(config, fluid_state(initial), container_boundary(config, initial));
}
}  // namespace

BackendChoice make_backend(const std::string& which, const Scene& scene, const InitialState& initial) {
  if (which == "cpu") return {make_cpu(scene, initial), "cpu backend, as asked"};
  if (which != "cuda" && which != "auto") throw BackendError("--backend: expected auto, cpu or cuda, got '" + which + "'");
  const GpuQuery q = query_gpus();
  if (q.devices.empty()) {
    if (which == "cuda") throw BackendError("--backend cuda: " + q.error + "; use --backend cpu");
    return {make_cpu(scene, initial), "cpu backend (auto: " + q.error + ")"};
  }
#if defined(DFPBF_HAVE_CUDA)
  try {
    constexpr int device = 0;
    // The DFPBF_CUDA_* variables first, so that a bad value stops the run
    // before any set-up.
    const CudaTuning tuning = cuda_tuning_from_environment();
    const EngineConfig config = make_engine_config(scene);
    auto b = make_cuda_backend(config, fluid_state(initial), container_boundary(config, initial), tuning, device);
    return {std::move(b), which == "cuda" ? "cuda backend, as asked" : "cuda backend (auto: a usable GPU was found)",
            device};
  } catch (const std::invalid_argument& e) {
    // A bad DFPBF_CUDA_* value (engine/cuda_tuning.h) is the user's mistake, not the GPU's: an
    // error with auto too, not a fall-back to the CPU.
    throw BackendError(e.what());
  } catch (const std::runtime_error& e) {
    if (which == "cuda") throw BackendError(e.what());
    return {make_cpu(scene, initial), std::string("cpu backend (auto: the GPU could not take the run: ") + e.what() + ")"};
  }
#else
  throw BackendError("--backend cuda: this build has no CUDA parts");
#endif
}

}  // namespace dfpbf
