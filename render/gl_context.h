// An off-screen OpenGL context behind one small interface, so figures render without a display
// (CI, ssh) and the backend can change. The backend is chosen when the project is configured
// (`-DADT_GL=osmesa|egl|off`, default: OSMesa where it is found, else EGL, else off):
//   osmesa  OSMesa (Debian 12, Mesa 22.3, llvmpipe) rendering into client memory;
//   egl     EGL surfaceless (EGL_MESA_platform_surfaceless) + an FBO; what remains once a
//           distribution drops OSMesa (upstream Mesa removed it in 25.1);
//   off     no GL at all: Create() throws and the 3-D figure is skipped.
// Only gl_context_<backend>.cc knows the backend; scene code issues plain GL calls into the
// bound framebuffer (never framebuffer 0, which an EGL surfaceless context does not have).
//
// Usage:
//   std::unique_ptr<GlContext> gl = GlContext::Create(640, 480);   // throws RunError on failure
//   gl->MakeCurrent();
//   glClearColor(1, 1, 1, 1); glClear(GL_COLOR_BUFFER_BIT);
//   ... legacy fixed-function or modern GL ...
//   Image img = gl->ReadPixels();  // rows top-to-bottom (GL's are bottom-to-top)
//
// Link note: an OSMesa build links libOSMesa only, never libGL (FACTS.md: -lGL before it makes
// glGetString return NULL and renders nothing); an EGL build links libEGL + libOpenGL only.
#pragma once

#include <memory>
#include <string>

#include "render/image.h"

namespace adt::render {

enum class GlBackend {
  kDefault,  // the one this build was configured with
  kOsMesa,
  kEgl,
};

class GlContext {
 public:
  // Creates a context with an RGBA8 colour buffer and a 24-bit depth buffer of the given size
  // (pixels, > 0). Throws RunError if the backend is unavailable or the size is unsupported.
  static std::unique_ptr<GlContext> Create(int width_px, int height_px,
                                           GlBackend backend = GlBackend::kDefault);
  // Whether this build has an off-screen GL backend at all (false with ADT_GL=off).
  static bool Available();
  // "osmesa", "egl" or "off": the backend this build was configured with.
  static const char* BuiltBackend();

  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Binds the context (and its buffer) to the calling thread.
  virtual void MakeCurrent() = 0;
  int width() const { return width_px_; }
  int height() const { return height_px_; }
  // GL_RENDERER of the bound context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string Renderer();
  // Finishes rendering and reads the colour buffer, flipped to rows top-to-bottom.
  Image ReadPixels();

 protected:
  GlContext(int width_px, int height_px) : width_px_(width_px), height_px_(height_px) {}

 private:
  int width_px_;
  int height_px_;
};

}  // namespace adt::render
