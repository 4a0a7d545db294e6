#pragma once

// The GL context behind one small interface with two backends: OSMesa (removed from
// Mesa 25.1) and EGL with a surfaceless display. Only gl_osmesa.cpp knows OSMesa and only
// gl_egl.cpp knows EGL; either may be left out of the build (-DWASHBOARD_GL).

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace washboard::render {

// Every GL entry point the renderer calls, fetched through the backend's proc-address
// lookup: the library we link need not export core-profile symbols.
#define WASHBOARD_GL_FUNCTIONS(X) \
  X(glGetString)                  \
  X(glGetIntegerv)                \
  X(glGetError)                   \
  X(glViewport)                   \
  X(glClearColor)                 \
  X(glClear)                      \
  X(glEnable)                     \
  X(glDisable)                    \
  X(glScissor)                    \
  X(glBlendFuncSeparate)          \
  X(glDrawArrays)                 \
  X(glReadPixels)                 \
  X(glPixelStorei)                \
  X(glFinish)                     \
  X(glGenTextures)                \
  X(glBindTexture)                \
  X(glTexImage2D)                 \
  X(glTexSubImage2D)              \
  X(glTexParameteri)              \
  X(glActiveTexture)              \
  X(glGenFramebuffers)            \
  X(glDeleteFramebuffers)         \
  X(glBindFramebuffer)            \
  X(glFramebufferRenderbuffer)    \
  X(glCheckFramebufferStatus)     \
  X(glGenRenderbuffers)           \
  X(glDeleteRenderbuffers)        \
  X(glBindRenderbuffer)           \
  X(glRenderbufferStorage)        \
  X(glCreateShader)               \
  X(glShaderSource)               \
  X(glCompileShader)              \
  X(glGetShaderiv)                \
  X(glGetShaderInfoLog)           \
  X(glCreateProgram)              \
  X(glAttachShader)               \
  X(glBindAttribLocation)         \
  X(glLinkProgram)                \
  X(glGetProgramiv)               \
  X(glGetProgramInfoLog)          \
  X(glUseProgram)                 \
  X(glGetUniformLocation)         \
  X(glUniform1i)                  \
  X(glUniform2f)                  \
  X(glGenVertexArrays)            \
  X(glBindVertexArray)            \
  X(glGenBuffers)                 \
  X(glBindBuffer)                 \
  X(glBufferData)                 \
  X(glVertexAttribPointer)        \
  X(glEnableVertexAttribArray)

struct GlFunctions {
#define WASHBOARD_GL_MEMBER(name) decltype(&::name) name = nullptr;
  WASHBOARD_GL_FUNCTIONS(WASHBOARD_GL_MEMBER)
#undef WASHBOARD_GL_MEMBER
};

enum class GlBackend { kAuto, kOsMesa, kEgl };

// "auto", "osmesa", "egl"; nullopt for anything else.
std::optional<GlBackend> parse_gl_backend(const std::string& name);
std::string gl_backend_name(GlBackend backend);
// The backends this build was compiled with, in the order "auto" tries them.
std::vector<GlBackend> compiled_gl_backends();

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void make_current() = 0;
  // Leaves this thread with no current context, so that another thread may take this one.
  virtual void release_current() = 0;
  virtual const GlFunctions& gl() const = 0;
  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)": part of the golden-checksum key.
  virtual std::string renderer() const = 0;
  virtual std::string version() const = 0;
  // "osmesa" or "egl" (never "auto").
  virtual std::string backend() const = 0;
};

// Throws RenderError when no context can be made: one line naming the backend(s) tried,
// why, and which package to install. kAuto tries compiled_gl_backends() in order.
std::unique_ptr<GlContext> create_gl_context(GlBackend backend);

// Chooses the backend of the process's contexts; call before the first is made. Choosing
// another backend once one exists throws RenderError (its pixels are already drawn).
void select_gl_backend(GlBackend backend);

// The process keeps its GL contexts for its whole life: making one costs far more than a
// figure (and llvmpipe reads LP_NUM_THREADS then). A thread that draws leases one for the
// time it draws: so several threads draw at once, each in a context of its own, and a
// context never serves two threads at a time. All contexts are made alike, with the same
// backend, so a figure's pixels do not depend on which one drew it (tests/render).
class GlLease {
 public:
  // Takes a free context, making one when all are leased, and makes it current here.
  GlLease();
  // Releases it: no context is current in this thread afterwards.
  ~GlLease();
  GlLease(const GlLease&) = delete;
  GlLease& operator=(const GlLease&) = delete;

  GlContext& context() const { return *context_; }
  std::size_t slot() const { return slot_; }  // which of the process's contexts: 0, 1, ...

 private:
  GlContext* context_;
  std::size_t slot_;
};

// The process's first context (made on first use, and not left current anywhere): what
// describes every context, for the provenance and the golden-checksum key. To draw, take a
// GlLease.
const GlContext& shared_gl_context();

// How many contexts the process has made so far.
std::size_t gl_context_count();

namespace detail {
// Fills every entry of WASHBOARD_GL_FUNCTIONS through the backend's proc-address lookup
// and reads GL_RENDERER and GL_VERSION; throws RenderError naming a missing entry point.
void load_gl_functions(const std::string& backend, void* (*lookup)(const char*), GlFunctions& gl,
                       std::string& renderer, std::string& version);
std::unique_ptr<GlContext> create_osmesa_context();  // only where WASHBOARD_HAVE_OSMESA
std::unique_ptr<GlContext> create_egl_context();     // only where WASHBOARD_HAVE_EGL
}  // namespace detail

// A single-sample colour target. Edges are anti-aliased in the geometry (render/canvas.h):
// llvmpipe's multisampling cost three quarters of a figure's time at 1600x1200.
class OffscreenTarget {
 public:
  explicit OffscreenTarget(const GlFunctions& gl) : gl_(gl) {}
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  // Makes (or keeps) a target of this size and binds it for drawing.
  void bind(int width, int height);
  // Reads RGBA rows in GL order (row 0 = window y 0).
  void read(std::vector<std::uint8_t>& rgba);

 private:
  void release();
  const GlFunctions& gl_;
  int width_ = 0, height_ = 0;
  GLuint fbo_ = 0, rb_ = 0;
};

}  // namespace washboard::render
