// A headless OpenGL 4.5 core context through EGL: no X server, no window, no DISPLAY.
// Display, in order of preference: the EGL device that is the CUDA device asked for (its
// EGL_NV_device_cuda attribute EGL_CUDA_DEVICE_NV equals the ordinal), other EGL devices
// (EGL_EXT_device_enumeration + EGL_EXT_platform_device; hardware before Mesa's software
// device), Mesa's surfaceless platform, the default display. libEGL is opened at run time (DFPBF_EGL_LIBRARY names another
// library, for tests), and GL is loaded through eglGetProcAddress: nothing links libEGL/libGL.
// The context is current on the constructing thread for the object's lifetime.
#pragma once

#include <memory>
#include <string>

namespace dfpbf::render {

class EglContext {
 public:
  // Throws RenderError naming what is missing: no libEGL, no EGL display, no OpenGL 4.5 core.
  // cuda_device >= 0: prefer the EGL device that is that CUDA device; -1: no preference.
  explicit EglContext(int cuda_device = -1);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  std::string renderer() const { return renderer_; }  // GL_RENDERER
  std::string version() const { return version_; }    // GL_VERSION
  std::string platform() const { return platform_; }  // which EGL display it got
  // Which device it got and why: the CUDA device asked for, or the fallback and the reason.
  std::string device_note() const { return device_note_; }
  bool on_cuda_device() const { return matched_cuda_; }  // the EGL device is the CUDA device asked for

  void make_current();

 private:
  struct State;
  std::unique_ptr<State> s_;
  bool matched_cuda_ = false;
  std::string renderer_, version_, platform_, device_note_;
};

}  // namespace dfpbf::render
