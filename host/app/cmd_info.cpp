// dfpbf info: what this build can do and what it finds on this machine.
#include "app/commands.h"
#include "engine/method_registry.h"
#include "engine/cuda_tuning.h"
#include "engine/device_query.h"

#if defined(DFPBF_HAVE_RENDER)
#include "render/frame_renderer.h"
#endif

#include <omp.h>

#include <cstdio>
#include <stdexcept>

namespace dfpbf::app {

int info_command() {
  std::printf("dfpbf 0.1.0\n");
  std::printf("backends:\n");
  std::printf("  cpu   OpenMP, %d threads (OMP_NUM_THREADS sets it)\n", omp_get_max_threads());
  const GpuQuery q = query_gpus();
  if (!q.built_with_cuda) {
    std::printf("  cuda  not built: %s\n", q.error.c_str());
  } else {
    std::printf("  cuda  built (%s)\n",
                q.runtime.c_str());
    if (q.devices.empty()) std::printf("        %s\n", q.error.c_str());
    for (const GpuDevice& d : q.devices)
      std::printf("        device %d: %s, compute %d.%d, %.1f GiB (%.1f GiB free)\n", d.index, d.name.c_str(),
                  d.compute_major, d.compute_minor, d.total_memory / 1073741824.0, d.free_memory / 1073741824.0);
    try {
      const CudaTuning t = cuda_tuning_from_environment();
      std::printf("        %d threads a particle (DFPBF_CUDA_LANES), %s (DFPBF_CUDA_DETERMINISTIC)%s\n", t.lanes,
                  t.deterministic ? "deterministic" : "not deterministic",
                  t.kernel_times ? ", every kernel timed (DFPBF_CUDA_KERNEL_TIMES)" : "");
      if (t.row_scratch) std::printf("        rows from one walk of the cells (DFPBF_CUDA_ROW_SCRATCH)\n");
    } catch (const std::invalid_argument& e) {
      std::printf("        %s\n", e.what());
    }
  }
  std::string methods;
  for (const std::string& m : builtin_methods().names()) methods += (methods.empty() ? "" : ", ") + m;
  std::printf("methods: %s\n", methods.c_str());
#if defined(DFPBF_HAVE_RENDER)
  try {
    // The device the CUDA backend would take (--backend auto picks device 0 when there is one).
    const int cuda_device = q.devices.empty() ? -1 : 0;
    render::FrameRenderer probe(64, 64, cuda_device);
    std::printf("renderer: %s\n", probe.description().c_str());
    std::printf("  render device: %s\n", probe.device_note().c_str());
#if defined(DFPBF_RENDER_CUDA_SHARING)
    std::printf("  CUDA-GL sharing: built; %s\n",
                probe.on_cuda_device()
                    ? "the renderer is on the CUDA device, so a CUDA run shares the vertex buffer"
                    : "not usable here (the renderer is not on a CUDA device): particles are uploaded");
#else
    std::printf("  CUDA-GL sharing: not built (no CUDA in this build): particles are uploaded\n");
#endif
  } catch (const std::exception& e) {
    std::printf("renderer: none: %s\n", e.what());
  }
#else
  std::printf("renderer: not built (DFPBF_RENDER=OFF, or python3-glad / libstb-dev missing when it was configured)\n");
#endif
  return kExitOk;
}

}  // namespace dfpbf::app
