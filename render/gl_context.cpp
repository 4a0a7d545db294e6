#include "render/gl_context.h"

#include <cstdlib>
#include <mutex>

#include "render/error.h"

namespace washboard::render {

std::optional<GlBackend> parse_gl_backend(const std::string& name) {
  if (name == "auto") return GlBackend::kAuto;
  if (name == "osmesa") return GlBackend::kOsMesa;
  if (name == "egl") return GlBackend::kEgl;
  return std::nullopt;
}

std::string gl_backend_name(GlBackend backend) {
  switch (backend) {
    case GlBackend::kOsMesa:
      return "osmesa";
    case GlBackend::kEgl:
      return "egl";
    case GlBackend::kAuto:
      break;
  }
  return "auto";
}

std::vector<GlBackend> compiled_gl_backends() {
  // EGL first: it is the backend that outlives OSMesa, and where both give the same
  // pixels (llvmpipe, tests/render) the order changes nothing but the provenance line.
  std::vector<GlBackend> out;
#ifdef WASHBOARD_HAVE_EGL
  out.push_back(GlBackend::kEgl);
#endif
#ifdef WASHBOARD_HAVE_OSMESA
  out.push_back(GlBackend::kOsMesa);
#endif
  return out;
}

namespace {

std::string compiled_list() {
  std::string out;
  for (GlBackend b : compiled_gl_backends()) out += (out.empty() ? "" : ", ") + gl_backend_name(b);
  return out.empty() ? "none" : out;
}

std::unique_ptr<GlContext> create_one(GlBackend backend) {
#ifdef WASHBOARD_HAVE_OSMESA
  if (backend == GlBackend::kOsMesa) return detail::create_osmesa_context();
#endif
#ifdef WASHBOARD_HAVE_EGL
  if (backend == GlBackend::kEgl) return detail::create_egl_context();
#endif
  throw RenderError("GL backend " + gl_backend_name(backend) +
                    " is not in this build (compiled with: " + compiled_list() +
                    "); choose one of those, or rebuild where its development package is "
                    "installed (-DWASHBOARD_GL=auto takes every backend found)");
}

}  // namespace

std::unique_ptr<GlContext> create_gl_context(GlBackend backend) {
  if (backend != GlBackend::kAuto) return create_one(backend);
  // A user who names an EGL device asked for EGL: its failure is not passed over for
  // another backend's pixels.
  const char* device = std::getenv("WASHBOARD_EGL_DEVICE");
  if (device && *device) {
#ifdef WASHBOARD_HAVE_EGL
    return create_one(GlBackend::kEgl);
#else
    throw RenderError(
        "WASHBOARD_EGL_DEVICE is set, but this build has no EGL backend "
        "(compiled with: " +
        compiled_list() + "); unset it");
#endif
  }
  std::string why;
  for (GlBackend b : compiled_gl_backends()) {
    try {
      return create_one(b);
    } catch (const RenderError& e) {
      why += (why.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  throw RenderError("no GL backend could make a context (tried: " + compiled_list() + "): " + why);
}

namespace {

// Every context of the process; `leased[i]` while a thread draws in contexts[i].
struct Pool {
  std::mutex mutex;
  GlBackend backend = GlBackend::kAuto;
  std::vector<std::unique_ptr<GlContext>> contexts;
  std::vector<bool> leased;
};

Pool& pool() {
  static Pool p;
  return p;
}

// Makes one more context; the caller holds the pool's mutex. A new context is current in
// the thread that made it: released, so that any thread may take it.
std::size_t add_context(Pool& p) {
  GlBackend backend = p.backend;
  if (backend == GlBackend::kAuto && !p.contexts.empty())
    backend = *parse_gl_backend(p.contexts.front()->backend());
  p.contexts.push_back(create_gl_context(backend));
  p.contexts.back()->release_current();
  p.leased.push_back(false);
  return p.contexts.size() - 1;
}

}  // namespace

void select_gl_backend(GlBackend backend) {
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  if (!p.contexts.empty() && backend != GlBackend::kAuto &&
      gl_backend_name(backend) != p.contexts.front()->backend())
    throw RenderError("GL backend " + gl_backend_name(backend) + " chosen after the " +
                      p.contexts.front()->backend() + " context was made");
  p.backend = backend;
}

GlLease::GlLease() {
  Pool& p = pool();
  {
    std::lock_guard lock(p.mutex);
    std::size_t i = 0;
    while (i < p.leased.size() && p.leased[i]) ++i;
    if (i == p.leased.size()) i = add_context(p);
    p.leased[i] = true;
    slot_ = i;
    context_ = p.contexts[i].get();
  }
  try {
    context_->make_current();
  } catch (...) {
    std::lock_guard lock(p.mutex);
    p.leased[slot_] = false;
    throw;
  }
}

GlLease::~GlLease() {
  context_->release_current();
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  p.leased[slot_] = false;
}

const GlContext& shared_gl_context() {
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  if (p.contexts.empty()) add_context(p);
  return *p.contexts.front();
}

std::size_t gl_context_count() {
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  return p.contexts.size();
}

namespace detail {

void load_gl_functions(const std::string& backend, void* (*lookup)(const char*), GlFunctions& gl,
                       std::string& renderer, std::string& version) {
#define WASHBOARD_GL_LOAD(name)                                 \
  gl.name = reinterpret_cast<decltype(gl.name)>(lookup(#name)); \
  if (!gl.name) throw RenderError(backend + ": the GL library has no entry point " #name);
  WASHBOARD_GL_FUNCTIONS(WASHBOARD_GL_LOAD)
#undef WASHBOARD_GL_LOAD
  auto str = [&](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(gl.glGetString(e));
    return std::string(s ? s : "unknown");
  };
  renderer = str(GL_RENDERER);
  version = str(GL_VERSION);
}

}  // namespace detail

OffscreenTarget::~OffscreenTarget() {
  release();
}

void OffscreenTarget::release() {
  if (fbo_) gl_.glDeleteFramebuffers(1, &fbo_);
  if (rb_) gl_.glDeleteRenderbuffers(1, &rb_);
  fbo_ = rb_ = 0;
  width_ = height_ = 0;
}

void OffscreenTarget::bind(int width, int height) {
  if (width != width_ || height != height_) {
    release();
    GLint max_size = 0;
    gl_.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (width > max_size || height > max_size)
      throw RenderError("figure " + std::to_string(width) + "x" + std::to_string(height) +
                        " exceeds the GL limit of " + std::to_string(max_size) + " pixels a side");
    gl_.glGenFramebuffers(1, &fbo_);
    gl_.glGenRenderbuffers(1, &rb_);
    gl_.glBindRenderbuffer(GL_RENDERBUFFER, rb_);
    gl_.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl_.glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_);
    if (gl_.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("incomplete framebuffer " + std::to_string(width) + "x" +
                        std::to_string(height));
    width_ = width;
    height_ = height;
  }
  gl_.glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_.glViewport(0, 0, width, height);
}

void OffscreenTarget::read(std::vector<std::uint8_t>& rgba) {
  gl_.glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl_.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  rgba.resize(static_cast<size_t>(width_) * height_ * 4);
  gl_.glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  if (GLenum err = gl_.glGetError(); err != GL_NO_ERROR)
    throw RenderError("GL error " + std::to_string(err) + " while reading pixels");
}

}  // namespace washboard::render
