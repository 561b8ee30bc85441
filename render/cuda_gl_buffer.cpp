#include "render/cuda_gl_buffer.h"
#include "render/render_error.h"

// cuda_gl_interop.h includes <GL/gl.h>, which the GPU machine does not have and which must not
// fight GLAD: the build puts a GL/gl.h of its own first on the include path that includes
// glad/gl.h (render/CMakeLists.txt), and GLAD comes first here.
#include <glad/gl.h>

#include <cuda_gl_interop.h>
#include <cuda_runtime.h>

#include <string>

namespace dfpbf::render {

namespace {

// A failure is cleared from CUDA's last-error slot before it is thrown: the run goes on without
// sharing, and the engine's next launch check must not take it for its own.
void check(cudaError_t e, const char* what) {
  if (e == cudaSuccess) return;
  cudaGetLastError();
  throw RenderError(std::string("CUDA-GL sharing: ") + what + ": " + cudaGetErrorString(e));
}

cudaGraphicsResource_t as_resource(void* p) { return static_cast<cudaGraphicsResource_t>(p); }

}  // namespace

CudaGlBuffer::CudaGlBuffer(unsigned gl_buffer) {
  int device = -1;
  check(cudaGetDevice(&device), "cudaGetDevice");
  // Which CUDA devices the current GL context runs on, where the driver says (a context that is
  // not NVIDIA's fails here or names none). Only a list without the engine's device rules
  // sharing out here; otherwise registration below is the test.
  unsigned count = 0;
  int devices[8] = {};
  if (cudaGLGetDevices(&count, devices, 8, cudaGLDeviceListAll) == cudaSuccess && count > 0) {
    bool same = false;
    for (unsigned i = 0; i < count && i < 8; ++i) same = same || devices[i] == device;
    if (!same)
      throw RenderError("CUDA-GL sharing: the OpenGL context runs on CUDA device " + std::to_string(devices[0]) +
                        ", the engine on device " + std::to_string(device));
  }
  cudaGetLastError();  // a failed query is no error of ours: clear it
  cudaGraphicsResource_t r = nullptr;
  check(cudaGraphicsGLRegisterBuffer(&r, static_cast<GLuint>(gl_buffer), cudaGraphicsRegisterFlagsWriteDiscard),
        "cudaGraphicsGLRegisterBuffer");
  resource_ = r;
}

CudaGlBuffer::~CudaGlBuffer() {
  if (resource_) cudaGraphicsUnregisterResource(as_resource(resource_));  // nothing to report from here
}

bool CudaGlBuffer::write(const std::function<bool(void*, std::size_t)>& fn) {
  cudaGraphicsResource_t r = as_resource(resource_);
  // Mapping on the legacy default stream orders it after GL's use of the buffer and before
  // any CUDA work that follows; the engine's stream is a blocking one, so it waits for it.
  check(cudaGraphicsMapResources(1, &r, 0), "cudaGraphicsMapResources");
  bool wrote = false;
  try {
    void* p = nullptr;
    std::size_t bytes = 0;
    check(cudaGraphicsResourceGetMappedPointer(&p, &bytes, r), "cudaGraphicsResourceGetMappedPointer");
    wrote = fn(p, bytes);
  } catch (...) {
    cudaGraphicsUnmapResources(1, &r, 0);
    throw;
  }
  check(cudaGraphicsUnmapResources(1, &r, 0), "cudaGraphicsUnmapResources");
  return wrote;
}

}  // namespace dfpbf::render
