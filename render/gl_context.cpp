#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <mutex>

#include "render/error.h"

namespace washboard::render {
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
    if (!ctx_) throw RenderError("OSMesa could not create a GL 3.3 context");
    // The default framebuffer is never drawn to (we draw into an FBO); it only has to exist.
    buffer_.assign(kBufferSize * kBufferSize, 0);
    make_current();
#define WASHBOARD_GL_LOAD(name)                                                 \
  gl_.name = reinterpret_cast<decltype(gl_.name)>(OSMesaGetProcAddress(#name)); \
  if (!gl_.name) throw RenderError("OSMesa has no GL entry point " #name);
    WASHBOARD_GL_FUNCTIONS(WASHBOARD_GL_LOAD)
#undef WASHBOARD_GL_LOAD
    auto str = [&](GLenum e) {
      const auto* s = reinterpret_cast<const char*>(gl_.glGetString(e));
      return std::string(s ? s : "unknown");
    };
    renderer_ = str(GL_RENDERER);
    version_ = str(GL_VERSION);
  }
  ~OsMesaContext() override {
    OSMesaDestroyContext(ctx_);
  }

  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSize, kBufferSize))
      throw RenderError("OSMesaMakeCurrent failed");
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

GlContext& shared_gl_context() {
  static std::unique_ptr<GlContext> ctx;
  static std::once_flag once;
  std::call_once(once, [] { ctx = create_osmesa_context(); });
  return *ctx;
}

OffscreenTarget::~OffscreenTarget() {
  release();
}

void OffscreenTarget::release() {
  if (msaa_fbo_) gl_.glDeleteFramebuffers(1, &msaa_fbo_);
  if (resolve_fbo_) gl_.glDeleteFramebuffers(1, &resolve_fbo_);
  if (msaa_rb_) gl_.glDeleteRenderbuffers(1, &msaa_rb_);
  if (resolve_rb_) gl_.glDeleteRenderbuffers(1, &resolve_rb_);
  msaa_fbo_ = resolve_fbo_ = msaa_rb_ = resolve_rb_ = 0;
  width_ = height_ = 0;
}

void OffscreenTarget::bind(int width, int height) {
  if (width != width_ || height != height_) {
    release();
    GLint max_size = 0, max_samples = 0;
    gl_.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    gl_.glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (width > max_size || height > max_size)
      throw RenderError("figure " + std::to_string(width) + "x" + std::to_string(height) +
                        " exceeds the GL limit of " + std::to_string(max_size) + " pixels a side");
    samples_ = max_samples >= 4 ? 4 : 0;
    auto make = [&](GLuint& fbo, GLuint& rb, int samples) {
      gl_.glGenFramebuffers(1, &fbo);
      gl_.glGenRenderbuffers(1, &rb);
      gl_.glBindRenderbuffer(GL_RENDERBUFFER, rb);
      if (samples > 0)
        gl_.glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
      else
        gl_.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
      gl_.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
      gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
      if (gl_.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw RenderError("incomplete framebuffer " + std::to_string(width) + "x" +
                          std::to_string(height));
    };
    make(resolve_fbo_, resolve_rb_, 0);
    if (samples_ > 0) make(msaa_fbo_, msaa_rb_, samples_);
    width_ = width;
    height_ = height;
  }
  gl_.glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 0 ? msaa_fbo_ : resolve_fbo_);
  gl_.glViewport(0, 0, width, height);
}

void OffscreenTarget::read(std::vector<std::uint8_t>& rgba) {
  if (samples_ > 0) {
    gl_.glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    gl_.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    gl_.glDisable(GL_SCISSOR_TEST);
    gl_.glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
  }
  gl_.glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  gl_.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  rgba.resize(static_cast<size_t>(width_) * height_ * 4);
  gl_.glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  if (GLenum err = gl_.glGetError(); err != GL_NO_ERROR)
    throw RenderError("GL error " + std::to_string(err) + " while reading pixels");
}

}  // namespace washboard::render
