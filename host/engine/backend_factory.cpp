#include "engine/backend_factory.h"

#include "engine/cpu_backend.h"
#include "engine/cuda_backend.h"
#include "engine/device_query.h"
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

namespace {
std::vector<Vec3> to_vec3s(const std::vector<glm::dvec3>& in) {
  std::vector<Vec3> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    out[i] = Vec3{static_cast<float>(in[i].x), static_cast<float>(in[i].y), static_cast<float>(in[i].z)};
  return out;
}

std::unique_ptr<Backend> make_cpu(const Scene& scene, const InitialState& initial) {
  return std::make_unique<CpuBackend>(make_engine_config(scene), to_vec3s(initial.fluid_positions),
                                      to_vec3s(initial.fluid_velocities), to_vec3s(initial.boundary_positions));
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
    auto b = make_cuda_backend(make_engine_config(scene), to_vec3s(initial.fluid_positions),
                               to_vec3s(initial.fluid_velocities), to_vec3s(initial.boundary_positions), device);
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
