// The configured GL backend (OSMesa or EGL) renders the golden 3-D scene: both use Mesa's llvmpipe,
// so the same scene must come out the same within a small tolerance whichever backend the build
// chose. Regenerate the golden deliberately with ADT_UPDATE_GOLDEN=1 (from an OSMesa build) and
// look at it before committing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "core/error.h"
#include "render/figures.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/synthetic_run.h"

namespace adt::render {
namespace {

FigureOptions SceneOptions() {
  FigureOptions o;
  o.width_px = 480;
  o.height_px = 300;
  o.draw_text = false;  // FreeType glyphs vary by version
  o.write_svg = false;
  return o;
}

RunData SceneRun() {
  SyntheticRunOptions s;
  s.duration_sec = 60.0;
  s.rate_hz = 5.0;
  return MakeSyntheticRun(s);
}

TEST(GlBackend, BuiltBackendIsOneOfTheThree) {
  const std::string b = GlContext::BuiltBackend();
  EXPECT_TRUE(b == "osmesa" || b == "egl" || b == "off") << b;
  EXPECT_EQ(GlContext::Available(), b != "off");
}

TEST(GlBackend, AskingForTheOtherBackendIsAClearError) {
  if (!GlContext::Available()) GTEST_SKIP() << "built with ADT_GL=off";
  const bool egl = std::string(GlContext::BuiltBackend()) == "egl";
  EXPECT_NO_THROW(GlContext::Create(8, 8, egl ? GlBackend::kEgl : GlBackend::kOsMesa));
  EXPECT_THROW(GlContext::Create(8, 8, egl ? GlBackend::kOsMesa : GlBackend::kEgl), RunError);
}

TEST(GlBackend, SceneMatchesTheGoldenWithinTolerance) {
  if (!GlContext::Available()) {
    EXPECT_THROW(RenderSceneFigure(SceneRun(), SceneOptions()), RunError);
    EXPECT_THROW(GlContext::Create(8, 8), RunError);
    return;
  }
  const Image img = RenderSceneFigure(SceneRun(), SceneOptions());
  const std::string golden = std::string(ADT_SOURCE_DIR) + "/test/render/golden/scene_3d_small.png";
  if (std::getenv("ADT_UPDATE_GOLDEN") != nullptr) WritePngAtomic(img, golden);
  const Image expected = ReadPng(golden);
  const ImageDiff d = CompareImages(img, expected, 24);
  ASSERT_TRUE(d.same_size);
  // Rasterisation is llvmpipe's in both backends; edges of lines and polygons may differ.
  EXPECT_LT(d.fraction_differing, 0.01) << GlContext::BuiltBackend() << ": max channel difference "
                                        << d.max_channel_difference;
  // And the scene is a scene: far from a blank image.
  const ImageDiff blank = CompareImages(img, Image(img.width, img.height), 24);
  EXPECT_GT(blank.fraction_differing, 0.2);
}

}  // namespace
}  // namespace adt::render
