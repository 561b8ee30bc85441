// CUDA-GL sharing of one GL buffer object: registered with CUDA once, mapped for CUDA around
// each write, so that a kernel writes the vertex buffer without a copy through the host.
// Compiled only in builds with CUDA (DFPBF_RENDER_CUDA_SHARING); no CUDA or GL types here.
// Needs the GL context current on the calling thread, and the CUDA device the engine uses set.
#pragma once

#include <cstddef>
#include <functional>

namespace dfpbf::render {

class CudaGlBuffer {
 public:
  // Registers gl_buffer (write-discard: CUDA overwrites it whole). Throws RenderError when the
  // current GL context is not on the current CUDA device (Mesa, another GPU) or CUDA refuses.
  explicit CudaGlBuffer(unsigned gl_buffer);
  ~CudaGlBuffer();  // unregisters
  CudaGlBuffer(const CudaGlBuffer&) = delete;
  CudaGlBuffer& operator=(const CudaGlBuffer&) = delete;

  // Maps the buffer, calls write(device pointer, its size in bytes) and unmaps (also when
  // write throws); returns what write returned. CUDA failures throw RenderError.
  bool write(const std::function<bool(void* device_ptr, std::size_t bytes)>& write);

 private:
  void* resource_ = nullptr;  // cudaGraphicsResource_t
};

}  // namespace dfpbf::render
