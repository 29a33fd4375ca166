// The OSMesa backend of GlContext (ADT_GL=osmesa).
#include <GL/osmesa.h>
#include <GL/gl.h>

#include <vector>

#include "core/error.h"
#include "render/gl_backend.h"

namespace adt::render {
namespace {

// OSMesa context and its colour buffer, owned together (OSMesa renders into client memory).
class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(int width_px, int height_px) : GlContext(width_px, height_px) {
    GLint max_size[2] = {0, 0};
    context_.reset(OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr));
    if (context_ == nullptr) throw RunError("OSMesaCreateContextExt failed: no off-screen GL context");
    buffer_.resize(static_cast<std::size_t>(width_px) * height_px * 4);
    MakeCurrent();
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_size[0]);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_size[1]);
    if (width_px > max_size[0] || height_px > max_size[1]) {
      throw RunError("off-screen GL: " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                     " exceeds the OSMesa maximum " + std::to_string(max_size[0]) + "x" +
                     std::to_string(max_size[1]));
    }
    // OSMesa's default is bottom-to-top, matching glReadPixels; ReadPixels flips.
  }

  void MakeCurrent() override {
    if (!OSMesaMakeCurrent(context_.get(), buffer_.data(), GL_UNSIGNED_BYTE, width(), height())) {
      throw RunError("OSMesaMakeCurrent failed");
    }
  }

 private:
  struct Destroy {
    void operator()(osmesa_context* c) const { OSMesaDestroyContext(c); }
  };
  std::unique_ptr<osmesa_context, Destroy> context_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

namespace internal {

const char* const kBuiltBackend = "osmesa";

std::unique_ptr<GlContext> CreateBackendContext(int width_px, int height_px) {
  return std::make_unique<OsMesaContext>(width_px, height_px);
}

}  // namespace internal
}  // namespace adt::render
