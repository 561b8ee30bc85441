#include "render/egl_context.h"
#include "render/render_error.h"

#include <glad/egl.h>
#include <glad/gl.h>

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace dfpbf::render {

namespace {

// libEGL stays loaded for the process: drivers do not like being unloaded.
void* g_egl_library = nullptr;
void* g_gl_library = nullptr;  // libOpenGL, only where eglGetProcAddress misses a GL function
using GetProcAddress = void (*(*)(const char*))();
GetProcAddress g_egl_get_proc = nullptr;

GLADapiproc load_egl(const char* name) {
  void* p = dlsym(g_egl_library, name);
  if (!p && g_egl_get_proc) return reinterpret_cast<GLADapiproc>(g_egl_get_proc(name));
  return reinterpret_cast<GLADapiproc>(p);
}

GLADapiproc load_gl(const char* name) {
  if (g_egl_get_proc)
    if (auto p = g_egl_get_proc(name)) return reinterpret_cast<GLADapiproc>(p);
  if (!g_gl_library) g_gl_library = dlopen("libOpenGL.so.0", RTLD_NOW | RTLD_LOCAL);
  return g_gl_library ? reinterpret_cast<GLADapiproc>(dlsym(g_gl_library, name)) : nullptr;
}

void open_egl_library() {
  if (g_egl_library) return;
  const char* env = std::getenv("DFPBF_EGL_LIBRARY");
  std::vector<std::string> names;
  if (env && *env) names = {env};
  else names = {"libEGL.so.1", "libEGL.so"};
  std::string tried;
  for (const std::string& n : names) {
    g_egl_library = dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (g_egl_library) break;
    const char* e = dlerror();
    tried += "\n  " + (e ? std::string(e) : n);
  }
  if (!g_egl_library)
    throw RenderError("no libEGL: cannot open it (install libegl1 and a driver: libegl-mesa0 + libgl1-mesa-dri for "
                      "software rendering, or the NVIDIA driver)" + tried);
  g_egl_get_proc = reinterpret_cast<GetProcAddress>(dlsym(g_egl_library, "eglGetProcAddress"));
  if (!g_egl_get_proc) {
    dlclose(g_egl_library);
    g_egl_library = nullptr;
    throw RenderError("no libEGL: the library opened has no eglGetProcAddress");
  }
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error " + std::to_string(e);
  }
}

struct Candidate {
  EGLDisplay display;
  std::string platform;
  int cuda_device = -1;  // the CUDA ordinal the EGL device reports (EGL_NV_device_cuda), or -1
};

// Every display worth trying, best first: with cuda_device >= 0 the EGL device that is that
// CUDA device (EGL_NV_device_cuda), then the other hardware devices, then software ones, then
// Mesa's surfaceless platform and the default display. `why_no_match` says why no device
// matched the CUDA device, when none did.
std::vector<Candidate> candidate_displays(int cuda_device, std::string& why_no_match) {
  std::vector<Candidate> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  bool any_reports_cuda = false;
  std::string reported;  // "EGL device 0 = CUDA 1, ..."
  if (has_extension(client, "EGL_EXT_platform_device") && eglQueryDevicesEXT && eglGetPlatformDisplayEXT) {
    EGLint n = 0;
    if (eglQueryDevicesEXT(0, nullptr, &n) && n > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(n));
      eglQueryDevicesEXT(n, devices.data(), &n);
      std::vector<Candidate> matching, hardware, software;
      for (EGLint i = 0; i < n; ++i) {
        const char* dev_ext = eglQueryDeviceStringEXT ? eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS) : nullptr;
        const bool is_software = has_extension(dev_ext, "EGL_MESA_device_software");
        int ordinal = -1;
        if (has_extension(dev_ext, "EGL_NV_device_cuda") && eglQueryDeviceAttribEXT) {
          EGLAttrib value = -1;
          if (eglQueryDeviceAttribEXT(devices[i], EGL_CUDA_DEVICE_NV, &value)) {
            ordinal = static_cast<int>(value);
            any_reports_cuda = true;
            reported += (reported.empty() ? "" : ", ") + std::string("EGL device ") + std::to_string(i) +
                        " = CUDA device " + std::to_string(ordinal);
          } else {
            eglGetError();  // clear it
          }
        }
        EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d == EGL_NO_DISPLAY) continue;
        std::string name = "EGL device " + std::to_string(i);
        if (ordinal >= 0) name += " (CUDA device " + std::to_string(ordinal) + ")";
        if (is_software) name += " (software)";
        Candidate c{d, name, ordinal};
        if (cuda_device >= 0 && ordinal == cuda_device) matching.push_back(c);
        else (is_software ? software : hardware).push_back(c);
      }
      if (cuda_device >= 0 && matching.empty())
        why_no_match = any_reports_cuda ? "no EGL device is CUDA device " + std::to_string(cuda_device) + " (" + reported + ")"
                                        : "no EGL device reports a CUDA device (EGL_NV_device_cuda missing)";
      out.insert(out.end(), matching.begin(), matching.end());
      out.insert(out.end(), hardware.begin(), hardware.end());
      out.insert(out.end(), software.begin(), software.end());
    }
  }
  if (cuda_device >= 0 && why_no_match.empty() && out.empty())
    why_no_match = "EGL has no device platform (EGL_EXT_platform_device), so no device can be matched to CUDA";
  if (has_extension(client, "EGL_MESA_platform_surfaceless") && eglGetPlatformDisplayEXT) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) out.push_back({d, "Mesa surfaceless platform", -1});
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY) out.push_back({d, "default EGL display", -1});
  return out;
}

// A display with an OpenGL 4.5 core context current on it.
struct OpenedDisplay {
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
  EGLint major = 0, minor = 0;  // EGL's version
};

// The OpenGL version and renderer that a context of the driver's own choosing gives ("4.1 ...
// on ..."), or "" when there is none: what to say when 4.5 core is not to be had.
std::string default_gl_version(EGLDisplay display, EGLConfig config) {
  std::string version;
  EGLContext any = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (any != EGL_NO_CONTEXT && eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, any)) {
    using GetString = const unsigned char* (*)(unsigned);
    if (auto get = reinterpret_cast<GetString>(load_gl("glGetString"))) {
      const unsigned char* v = get(0x1F02 /* GL_VERSION */);
      const unsigned char* r = get(0x1F01 /* GL_RENDERER */);
      version = std::string(v ? reinterpret_cast<const char*>(v) : "?") + " on " +
                (r ? reinterpret_cast<const char*>(r) : "?");
    }
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  if (any != EGL_NO_CONTEXT) eglDestroyContext(display, any);
  return version;
}

// Initialises c's display and makes an OpenGL 4.5 core context current on it, with the GL
// functions loaded. When it cannot, adds why to `why` (and to old_gl the older OpenGL the
// driver gives, if it said), leaves the display terminated and returns false.
bool open_display(const Candidate& c, OpenedDisplay& out, std::string& why, std::string& old_gl) {
  if (!eglInitialize(c.display, &out.major, &out.minor)) {
    why += "\n  " + c.platform + ": eglInitialize failed (" + egl_error_name(eglGetError()) + ")";
    return false;
  }
  gladLoadEGL(c.display, load_egl);  // the display's extensions
  auto fail = [&](const std::string& what) {
    const EGLint e = eglGetError();
    why += "\n  " + c.platform + ": " + what + (e == EGL_SUCCESS ? std::string() : " (" + egl_error_name(e) + ")");
    eglTerminate(c.display);
    return false;
  };
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("no desktop OpenGL (eglBindAPI)");
  const bool surfaceless = has_extension(eglQueryString(c.display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, surfaceless ? 0 : EGL_PBUFFER_BIT,
                                   EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(c.display, config_attribs, &config, 1, &configs) || configs < 1)
    return fail("no OpenGL config");
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext ctx = eglCreateContext(c.display, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx == EGL_NO_CONTEXT) {
    const std::string older = default_gl_version(c.display, config);
    if (!older.empty()) old_gl = older;
    return fail("no OpenGL 4.5 core context" + (old_gl.empty() ? std::string() : ": the driver gives OpenGL " + old_gl));
  }
  EGLSurface surface = EGL_NO_SURFACE;
  if (!surfaceless) {
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(c.display, config, pbuffer_attribs);
    if (surface == EGL_NO_SURFACE) {
      eglDestroyContext(c.display, ctx);
      return fail("no pbuffer surface");
    }
  }
  if (!eglMakeCurrent(c.display, surface, surface, ctx)) {
    if (surface != EGL_NO_SURFACE) eglDestroySurface(c.display, surface);
    eglDestroyContext(c.display, ctx);
    return fail("eglMakeCurrent failed");
  }
  const int gl = gladLoadGL(load_gl);
  if (!gl || !GLAD_GL_VERSION_4_5) {
    eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface != EGL_NO_SURFACE) eglDestroySurface(c.display, surface);
    eglDestroyContext(c.display, ctx);
    return fail(gl ? "OpenGL version too old: " + std::to_string(GLAD_VERSION_MAJOR(gl)) + "." +
                         std::to_string(GLAD_VERSION_MINOR(gl)) + ", 4.5 core needed"
                   : "cannot load the OpenGL functions");
  }
  out.surface = surface;
  out.context = ctx;
  return true;
}

}  // namespace

struct EglContext::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
};

EglContext::EglContext(int cuda_device) : s_(std::make_unique<State>()) {
  open_egl_library();
  if (!gladLoadEGL(EGL_NO_DISPLAY, load_egl))
    throw RenderError("no libEGL: the EGL library opened does not provide EGL's entry points");

  std::string why;  // what went wrong with each display tried
  std::string old_gl;  // a display that gives only an older OpenGL
  std::string why_no_match;
  for (const Candidate& c : candidate_displays(cuda_device, why_no_match)) {
    OpenedDisplay opened;
    if (!open_display(c, opened, why, old_gl)) continue;
    s_->display = c.display;
    s_->surface = opened.surface;
    s_->context = opened.context;
    platform_ = c.platform + ", EGL " + std::to_string(opened.major) + "." + std::to_string(opened.minor);
    matched_cuda_ = cuda_device >= 0 && c.cuda_device == cuda_device;
    if (cuda_device < 0)
      device_note_ = c.platform + " (the first that gives OpenGL 4.5 core; no CUDA device to match)";
    else if (matched_cuda_)
      device_note_ = c.platform + ": the CUDA device " + std::to_string(cuda_device) + " (EGL_NV_device_cuda)";
    else
      device_note_ = c.platform + ", not CUDA device " + std::to_string(cuda_device) + ": " +
                     (why_no_match.empty() ? "the matching EGL device gave no OpenGL 4.5 core context" : why_no_match) +
                     "; fell back to the first that gives OpenGL 4.5 core (no CUDA-GL sharing)";
    const GLubyte* r = glGetString(GL_RENDERER);
    const GLubyte* v = glGetString(GL_VERSION);
    renderer_ = r ? reinterpret_cast<const char*>(r) : "unknown";
    version_ = v ? reinterpret_cast<const char*>(v) : "unknown";
    return;
  }
  if (why.empty()) throw RenderError("no EGL display: libEGL found none (no GPU driver and no Mesa EGL)");
  if (!old_gl.empty())
    throw RenderError("OpenGL version too old: OpenGL 4.5 core is needed, the driver gives " + old_gl + why);
  throw RenderError("no usable EGL display for OpenGL 4.5 core:" + why);
}

EglContext::~EglContext() {
  if (s_->display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(s_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (s_->surface != EGL_NO_SURFACE) eglDestroySurface(s_->display, s_->surface);
  eglDestroyContext(s_->display, s_->context);
  eglTerminate(s_->display);
}

void EglContext::make_current() {
  if (!eglMakeCurrent(s_->display, s_->surface, s_->surface, s_->context))
    throw RenderError("eglMakeCurrent failed (" + egl_error_name(eglGetError()) + ")");
}

}  // namespace dfpbf::render
