// A headless OpenGL 4.5 core context through EGL: no X server, no window, no DISPLAY.
// Display, in order of preference: an EGL device (EGL_EXT_device_enumeration +
// EGL_EXT_platform_device; hardware before Mesa's software device), Mesa's surfaceless
// platform, the default display. libEGL is opened at run time (DFPBF_EGL_LIBRARY names another
// library, for tests), and GL is loaded through eglGetProcAddress: nothing links libEGL/libGL.
// The context is current on the constructing thread for the object's lifetime.
#pragma once

#include <memory>
#include <string>

namespace dfpbf::render {

class EglContext {
 public:
  // Throws RenderError naming what is missing: no libEGL, no EGL display, no OpenGL 4.5 core.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  std::string renderer() const { return renderer_; }  // GL_RENDERER
  std::string version() const { return version_; }    // GL_VERSION
  std::string platform() const { return platform_; }  // which EGL display it got

  void make_current();

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::string renderer_, version_, platform_;
};

}  // namespace dfpbf::render
