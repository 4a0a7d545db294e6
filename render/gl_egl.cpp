// The EGL backend: a surfaceless display (EGL_MESA_platform_surfaceless), or one device
// of EGL_EXT_platform_device when WASHBOARD_EGL_DEVICE names it, with no window and no
// pbuffer: the figures are drawn into the same FBO as with OSMesa. On Debian 12:
// libegl1 + libegl-mesa0 (run time), libegl-dev (build).
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>

#include "render/error.h"
#include "render/gl_context.h"

namespace washboard::render::detail {
namespace {

// What to do when the EGL library or Mesa's driver is missing. The other backend is named
// only where this build has it.
constexpr const char* kInstall =
    "; install libegl1 and libegl-mesa0 with libgl1-mesa-dri (Debian/Ubuntu) or mesa-libEGL "
    "(Fedora)"
#ifdef WASHBOARD_HAVE_OSMESA
    ", or use the OSMesa backend (--gl-backend osmesa)"
#endif
    ;
// What to do when the device WASHBOARD_EGL_DEVICE names is not there: no package helps.
constexpr const char* kDeviceHint =
    "; unset WASHBOARD_EGL_DEVICE to draw on Mesa's surfaceless display";

std::string egl_error_name(EGLint code) {
  switch (code) {
#define WASHBOARD_EGL_ERROR(e) \
  case e:                      \
    return #e;
    WASHBOARD_EGL_ERROR(EGL_SUCCESS)
    WASHBOARD_EGL_ERROR(EGL_NOT_INITIALIZED)
    WASHBOARD_EGL_ERROR(EGL_BAD_ACCESS)
    WASHBOARD_EGL_ERROR(EGL_BAD_ALLOC)
    WASHBOARD_EGL_ERROR(EGL_BAD_ATTRIBUTE)
    WASHBOARD_EGL_ERROR(EGL_BAD_CONFIG)
    WASHBOARD_EGL_ERROR(EGL_BAD_CONTEXT)
    WASHBOARD_EGL_ERROR(EGL_BAD_DISPLAY)
    WASHBOARD_EGL_ERROR(EGL_BAD_MATCH)
    WASHBOARD_EGL_ERROR(EGL_BAD_PARAMETER)
#undef WASHBOARD_EGL_ERROR
  }
  return "EGL error " + std::to_string(code);
}

[[noreturn]] void fail(const std::string& what, const char* hint = kInstall) {
  throw RenderError("GL backend egl: " + what + hint);
}
[[noreturn]] void fail_egl(const std::string& call) {
  fail(call + " failed (" + egl_error_name(eglGetError()) + ")");
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// The display: the surfaceless platform (Mesa picks a render node if there is one, else
// llvmpipe), or the device WASHBOARD_EGL_DEVICE numbers (0, 1, ... in EGL's order).
EGLDisplay open_display() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const char* device = std::getenv("WASHBOARD_EGL_DEVICE");
  if (device && *device) {
    char* end = nullptr;
    const long index = std::strtol(device, &end, 10);
    if (*end != '\0' || index < 0)
      fail("WASHBOARD_EGL_DEVICE must be a device number 0, 1, ... (got \"" + std::string(device) +
               "\")",
           kDeviceHint);
    if (!has_extension(client, "EGL_EXT_platform_device"))
      fail("WASHBOARD_EGL_DEVICE is set but EGL has no EGL_EXT_platform_device", kDeviceHint);
    auto query =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (!query || !query(16, devices, &count)) fail_egl("eglQueryDevicesEXT");
    if (index >= count)
      fail("WASHBOARD_EGL_DEVICE=" + std::string(device) + " but EGL has " + std::to_string(count) +
               " device(s), numbered from 0",
           kDeviceHint);
    EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[index], nullptr);
    if (d == EGL_NO_DISPLAY) fail_egl("eglGetPlatformDisplay(device " + std::string(device) + ")");
    return d;
  }
  if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
    fail("EGL has no EGL_MESA_platform_surfaceless (no Mesa EGL driver found)");
  EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY) fail_egl("eglGetPlatformDisplay(surfaceless)");
  return d;
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    display_ = open_display();
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) fail_egl("eglInitialize");
    const char* ext = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_extension(ext, "EGL_KHR_surfaceless_context"))
      fail("the EGL display has no EGL_KHR_surfaceless_context");
    if (!eglBindAPI(EGL_OPENGL_API)) fail_egl("eglBindAPI(EGL_OPENGL_API)");
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(display_, want, &config, 1, &n) || n < 1)
        fail("no EGL config renders desktop OpenGL");
    }
    // Core 3.3 first; compatibility 3.3 as a fallback (same GL calls work in both).
    for (EGLint profile :
         {EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT}) {
      const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                3,
                                EGL_CONTEXT_MINOR_VERSION,
                                3,
                                EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                profile,
                                EGL_NONE};
      ctx_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attribs);
      if (ctx_ != EGL_NO_CONTEXT) break;
    }
    if (ctx_ == EGL_NO_CONTEXT) fail_egl("eglCreateContext(OpenGL 3.3)");
    make_current();
    load_gl_functions(
        "GL backend egl", [](const char* name) { return (void*)eglGetProcAddress(name); }, gl_,
        renderer_, version_);
  }
  ~EglContext() override {
    // The display is left initialised: EGL shares one per platform and device in the
    // process, and terminating it would pull it from under any other context.
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, ctx_);
  }

  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
      throw RenderError("eglMakeCurrent failed (" + egl_error_name(eglGetError()) + ")");
  }
  void release_current() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  const GlFunctions& gl() const override { return gl_; }
  std::string renderer() const override { return renderer_; }
  std::string version() const override { return version_; }
  std::string backend() const override { return "egl"; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  GlFunctions gl_;
  std::string renderer_, version_;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context() {
  return std::make_unique<EglContext>();
}

}  // namespace washboard::render::detail
