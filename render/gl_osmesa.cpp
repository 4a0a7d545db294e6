// The OSMesa backend: Mesa's off-screen library, on Debian 12 libosmesa6(-dev). Gone from
// Mesa 25.1; a build without it is -DWASHBOARD_GL=egl.
// First: GL/osmesa.h includes GL/gl.h, which must see GL_GLEXT_PROTOTYPES.
#include "render/gl_context.h"

#include <GL/osmesa.h>

#include "render/error.h"

namespace washboard::render::detail {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    // Core 3.3 first; compatibility 3.3 as a fallback (same GL calls work in both).
    for (int profile : {OSMESA_CORE_PROFILE, OSMESA_COMPAT_PROFILE}) {
      const int attribs[] = {OSMESA_FORMAT,
                             OSMESA_RGBA,
                             OSMESA_DEPTH_BITS,
                             0,
                             OSMESA_STENCIL_BITS,
                             0,
                             OSMESA_PROFILE,
                             profile,
                             OSMESA_CONTEXT_MAJOR_VERSION,
                             3,
                             OSMESA_CONTEXT_MINOR_VERSION,
                             3,
                             0};
      ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
      if (ctx_) break;
    }
    if (!ctx_)
      throw RenderError(
          "GL backend osmesa: OSMesa could not create a GL 3.3 context; install libosmesa6 "
          "and libgl1-mesa-dri (Debian/Ubuntu; Mesa 25.1 and later have no OSMesa)"
#ifdef WASHBOARD_HAVE_EGL
          ", or use the EGL backend (--gl-backend egl)"
#endif
      );
    // The default framebuffer is never drawn to (we draw into an FBO); it only has to exist.
    buffer_.assign(kBufferSize * kBufferSize, 0);
    make_current();
    load_gl_functions(
        "GL backend osmesa", [](const char* name) { return (void*)OSMesaGetProcAddress(name); },
        gl_, renderer_, version_);
  }
  ~OsMesaContext() override {
    OSMesaDestroyContext(ctx_);
  }

  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSize, kBufferSize))
      throw RenderError("OSMesaMakeCurrent failed");
  }
  void release_current() override {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  }
  const GlFunctions& gl() const override {
    return gl_;
  }
  std::string renderer() const override {
    return renderer_;
  }
  std::string version() const override {
    return version_;
  }
  std::string backend() const override {
    return "osmesa";
  }

 private:
  static constexpr int kBufferSize = 16;
  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint32_t> buffer_;
  GlFunctions gl_;
  std::string renderer_, version_;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() {
  return std::make_unique<OsMesaContext>();
}

}  // namespace washboard::render::detail
