// The EGL backend of GlContext (ADT_GL=egl): a surfaceless display (EGL_MESA_platform_surfaceless,
// so no X, Wayland or GPU is needed; Mesa gives llvmpipe), a desktop-GL compatibility context (the
// scene uses fixed-function calls), and a framebuffer object with RGBA8 colour and 24-bit depth
// renderbuffers that stays bound as the draw and read target.
#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdio>
#include <string>

#include "core/error.h"
#include "render/gl_backend.h"

namespace adt::render {
namespace {

std::string EglErrorText() {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

// One display for the process: eglInitialize on a display that is already initialised is a no-op
// that returns the same display, and eglTerminate would destroy every other context on it.
EGLDisplay SurfacelessDisplay() {
  static EGLDisplay display = [] {
    const auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr) throw RunError("EGL: eglGetPlatformDisplayEXT is missing");
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d == EGL_NO_DISPLAY) throw RunError("EGL: no surfaceless display (Mesa's libegl-mesa0 missing?)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) throw RunError("EGL: eglInitialize failed (" + EglErrorText() + ")");
    return d;
  }();
  return display;
}

class EglContext final : public GlContext {
 public:
  EglContext(int width_px, int height_px) : GlContext(width_px, height_px), display_(SurfacelessDisplay()) {
    if (!eglBindAPI(EGL_OPENGL_API)) throw RunError("EGL: desktop OpenGL is not available (" + EglErrorText() + ")");
    // The default surface type asks for windows, which a surfaceless display has none of; we
    // render into an FBO, so any pbuffer-capable config (or none, where EGL allows it) will do.
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1) {
      const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
      if (extensions == nullptr || std::string(extensions).find("EGL_KHR_no_config_context") == std::string::npos) {
        throw RunError("EGL: no OpenGL config on the surfaceless display (" + EglErrorText() + ")");
      }
      config = EGL_NO_CONFIG_KHR;
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                      EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) throw RunError("EGL: eglCreateContext failed (" + EglErrorText() + ")");
    Bind();
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (width_px > max_size || height_px > max_size) {
      Release();
      throw RunError("off-screen GL: " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                     " exceeds the EGL renderbuffer maximum " + std::to_string(max_size));
    }
    glGenFramebuffers(1, &framebuffer_);
    glGenRenderbuffers(2, renderbuffers_);
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_px, height_px);
    glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width_px, height_px);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers_[0]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, renderbuffers_[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      Release();
      throw RunError("EGL: the off-screen framebuffer is incomplete");
    }
    glViewport(0, 0, width_px, height_px);
  }

  ~EglContext() override { Release(); }

  void MakeCurrent() override {
    Bind();
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  }

 private:
  void Bind() {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw RunError("EGL: eglMakeCurrent failed (" + EglErrorText() + ")");
    }
  }
  void Release() {
    if (context_ == EGL_NO_CONTEXT) return;
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      if (framebuffer_ != 0) glDeleteFramebuffers(1, &framebuffer_);
      glDeleteRenderbuffers(2, renderbuffers_);
    }
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    context_ = EGL_NO_CONTEXT;
  }

  EGLDisplay display_;
  EGLContext context_ = EGL_NO_CONTEXT;
  GLuint framebuffer_ = 0;
  GLuint renderbuffers_[2] = {0, 0};
};

}  // namespace

namespace internal {

const char* const kBuiltBackend = "egl";

std::unique_ptr<GlContext> CreateBackendContext(int width_px, int height_px) {
  return std::make_unique<EglContext>(width_px, height_px);
}

}  // namespace internal
}  // namespace adt::render
