#include "render/gl_context.h"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cstring>
#include <vector>

#include "core/error.h"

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

std::unique_ptr<GlContext> GlContext::Create(int width_px, int height_px, GlBackend backend) {
  if (width_px <= 0 || height_px <= 0) {
    throw RunError("off-screen GL: size must be positive, got " + std::to_string(width_px) + "x" +
                   std::to_string(height_px));
  }
  switch (backend) {
    case GlBackend::kDefault:
    case GlBackend::kOsMesa:
      return std::make_unique<OsMesaContext>(width_px, height_px);
  }
  throw RunError("off-screen GL: unknown backend");
}

std::string GlContext::Renderer() {
  MakeCurrent();
  const GLubyte* text = glGetString(GL_RENDERER);
  return text == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(text));
}

Image GlContext::ReadPixels() {
  MakeCurrent();
  glFinish();
  std::vector<unsigned char> raw(static_cast<std::size_t>(width()) * height() * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width(), height(), GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  Image image(width(), height());
  const std::size_t row_bytes = static_cast<std::size_t>(width()) * 4;
  for (int y = 0; y < height(); ++y) {
    // GL row 0 is the bottom row.
    std::memcpy(&image.at(0, y), raw.data() + (height() - 1 - y) * row_bytes, row_bytes);
  }
  return image;
}

}  // namespace adt::render
