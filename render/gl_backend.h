// The one function each gl_context_<backend>.cc defines: a context of the configured backend.
// Private to render/.
#pragma once

#include <memory>

#include "render/gl_context.h"

namespace adt::render::internal {

// Throws RunError if the backend cannot create a context (or the build has none).
std::unique_ptr<GlContext> CreateBackendContext(int width_px, int height_px);
extern const char* const kBuiltBackend;  // "osmesa" | "egl" | "off"

}  // namespace adt::render::internal
