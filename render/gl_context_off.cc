// ADT_GL=off: a build without any off-screen GL. Create() throws; figures skip the 3-D scene.
#include <string>

#include "core/error.h"
#include "render/figures.h"
#include "render/gl_backend.h"

namespace adt::render {
namespace internal {

const char* const kBuiltBackend = "off";

std::unique_ptr<GlContext> CreateBackendContext(int, int) {
  throw RunError("off-screen GL: this build has none (configured with -DADT_GL=off)");
}

}  // namespace internal

// Unreachable without a context, but the interface must link.
std::string GlContext::Renderer() { return {}; }
Image GlContext::ReadPixels() { throw RunError("off-screen GL: this build has none"); }

Image RenderSceneFigure(const RunData& run, const FigureOptions& options) {
  // Bad input is still bad input, whatever the build.
  std::string why;
  if (!options.IsValid(&why)) throw InputError("figure options: " + why);
  ValidateRunData(run);
  throw RunError("the 3-D scene needs off-screen GL; this build has none (configured with -DADT_GL=off)");
}

}  // namespace adt::render
