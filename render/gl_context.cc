// Backend selection only: no GL call here, so a build without GL (ADT_GL=off) links it too.
#include "render/gl_context.h"

#include <string>
#include <string_view>

#include "core/error.h"
#include "render/gl_backend.h"

namespace adt::render {

std::unique_ptr<GlContext> GlContext::Create(int width_px, int height_px, GlBackend backend) {
  if (width_px <= 0 || height_px <= 0) {
    throw RunError("off-screen GL: size must be positive, got " + std::to_string(width_px) + "x" +
                   std::to_string(height_px));
  }
  const bool wanted = backend == GlBackend::kDefault ||
                      (backend == GlBackend::kOsMesa && std::string_view(internal::kBuiltBackend) == "osmesa") ||
                      (backend == GlBackend::kEgl && std::string_view(internal::kBuiltBackend) == "egl");
  if (!wanted) {
    throw RunError(std::string("off-screen GL: this build renders through ") + internal::kBuiltBackend +
                   " (configure with -DADT_GL=osmesa|egl to change it)");
  }
  return internal::CreateBackendContext(width_px, height_px);
}

bool GlContext::Available() { return std::string_view(internal::kBuiltBackend) != "off"; }

const char* GlContext::BuiltBackend() { return internal::kBuiltBackend; }

}  // namespace adt::render
