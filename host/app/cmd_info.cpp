// dfpbf info: what this build can do and what it finds on this machine.
#include "app/commands.h"
#include "engine/device_query.h"

#if defined(DFPBF_HAVE_RENDER)
#include "render/frame_renderer.h"
#endif

#include <omp.h>

#include <cstdio>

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
  }
  std::printf("methods: pbf, rpbf, dfpbf, rdfpbf\n");
#if defined(DFPBF_HAVE_RENDER)
  try {
    render::FrameRenderer probe(64, 64);
    std::printf("renderer: %s\n", probe.description().c_str());
  } catch (const std::exception& e) {
    std::printf("renderer: none: %s\n", e.what());
  }
#else
  std::printf("renderer: not built (DFPBF_RENDER=OFF, or python3-glad / libstb-dev missing when it was configured)\n");
#endif
  return kExitOk;
}

}  // namespace dfpbf::app
