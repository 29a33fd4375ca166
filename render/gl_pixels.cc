// The GlContext members that issue GL calls, shared by the OSMesa and EGL backends (not built
// with ADT_GL=off).
#include <GL/gl.h>

#include <cstring>
#include <vector>

#include "render/gl_context.h"

namespace adt::render {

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
