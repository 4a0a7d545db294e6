#pragma once

// The GL context behind one small interface, so that an EGL surfaceless backend can
// replace OSMesa (removed from Mesa 25.1): only create_osmesa_context() knows OSMesa.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace washboard::render {

// Every GL entry point the renderer calls, fetched through the backend's proc-address
// lookup: the library we link need not export core-profile symbols.
#define WASHBOARD_GL_FUNCTIONS(X)     \
  X(glGetString)                      \
  X(glGetIntegerv)                    \
  X(glGetError)                       \
  X(glViewport)                       \
  X(glClearColor)                     \
  X(glClear)                          \
  X(glEnable)                         \
  X(glDisable)                        \
  X(glScissor)                        \
  X(glBlendFuncSeparate)              \
  X(glDrawArrays)                     \
  X(glReadPixels)                     \
  X(glPixelStorei)                    \
  X(glFinish)                         \
  X(glGenTextures)                    \
  X(glBindTexture)                    \
  X(glTexImage2D)                     \
  X(glTexSubImage2D)                  \
  X(glTexParameteri)                  \
  X(glActiveTexture)                  \
  X(glGenFramebuffers)                \
  X(glDeleteFramebuffers)             \
  X(glBindFramebuffer)                \
  X(glFramebufferRenderbuffer)        \
  X(glCheckFramebufferStatus)         \
  X(glBlitFramebuffer)                \
  X(glGenRenderbuffers)               \
  X(glDeleteRenderbuffers)            \
  X(glBindRenderbuffer)               \
  X(glRenderbufferStorage)            \
  X(glRenderbufferStorageMultisample) \
  X(glCreateShader)                   \
  X(glShaderSource)                   \
  X(glCompileShader)                  \
  X(glGetShaderiv)                    \
  X(glGetShaderInfoLog)               \
  X(glCreateProgram)                  \
  X(glAttachShader)                   \
  X(glBindAttribLocation)             \
  X(glLinkProgram)                    \
  X(glGetProgramiv)                   \
  X(glGetProgramInfoLog)              \
  X(glUseProgram)                     \
  X(glGetUniformLocation)             \
  X(glUniform1i)                      \
  X(glUniform2f)                      \
  X(glGenVertexArrays)                \
  X(glBindVertexArray)                \
  X(glGenBuffers)                     \
  X(glBindBuffer)                     \
  X(glBufferData)                     \
  X(glVertexAttribPointer)            \
  X(glEnableVertexAttribArray)

struct GlFunctions {
#define WASHBOARD_GL_MEMBER(name) decltype(&::name) name = nullptr;
  WASHBOARD_GL_FUNCTIONS(WASHBOARD_GL_MEMBER)
#undef WASHBOARD_GL_MEMBER
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void make_current() = 0;
  virtual const GlFunctions& gl() const = 0;
  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)": part of the golden-checksum key.
  virtual std::string renderer() const = 0;
  virtual std::string version() const = 0;
};

// Throws RenderError when no context can be made (no OSMesa, no GL 3.3).
std::unique_ptr<GlContext> create_osmesa_context();

// The one context of the process, made on first use: llvmpipe reads LP_NUM_THREADS then,
// and making a context costs far more than a figure.
GlContext& shared_gl_context();

// A 4x multisampled colour target resolved into a single-sample one. Multisampling is
// done by the rasteriser with fixed sample positions, so it is as deterministic as the
// rest of llvmpipe, and far cheaper than supersampling at 1600x1200.
class OffscreenTarget {
 public:
  explicit OffscreenTarget(const GlFunctions& gl) : gl_(gl) {}
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  // Makes (or keeps) a target of this size and binds it for drawing.
  void bind(int width, int height);
  // Resolves the samples and reads RGBA rows in GL order (row 0 = window y 0).
  void read(std::vector<std::uint8_t>& rgba);
  int samples() const { return samples_; }

 private:
  void release();
  const GlFunctions& gl_;
  int width_ = 0, height_ = 0, samples_ = 0;
  GLuint msaa_fbo_ = 0, msaa_rb_ = 0, resolve_fbo_ = 0, resolve_rb_ = 0;
};

}  // namespace washboard::render
