#include "render/gl_context.h"

#include <GL/gl.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace adt::render {
namespace {

TEST(GlContext, ClearsToColourWithoutADisplay) {
  auto gl = GlContext::Create(64, 48);
  EXPECT_FALSE(gl->Renderer().empty());  // empty if libGL shadowed libOSMesa (FACTS.md)
  gl->MakeCurrent();
  glClearColor(0.2f, 0.4f, 0.6f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const Image img = gl->ReadPixels();
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  for (const Rgba8& p : img.pixels) {
    ASSERT_NEAR(p.r, 51, 1);
    ASSERT_NEAR(p.g, 102, 1);
    ASSERT_NEAR(p.b, 153, 1);
  }
}

// A triangle in the lower-left half of the viewport (in GL's bottom-up convention): after the flip
// to top-to-bottom rows it must cover exactly the pixels below the anti-diagonal.
TEST(GlContext, TriangleCoversExpectedPixelsTopToBottom) {
  constexpr int kW = 40, kH = 40;
  auto gl = GlContext::Create(kW, kH);
  gl->MakeCurrent();
  glViewport(0, 0, kW, kH);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, kW, 0, kH, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glColor3f(1, 0, 0);
  glBegin(GL_TRIANGLES);  // GL coordinates: (0,0) is the bottom-left corner
  glVertex2f(0, 0);
  glVertex2f(kW, 0);
  glVertex2f(0, kH);
  glEnd();
  const Image img = gl->ReadPixels();
  int mismatches = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      // Pixel centre in GL coordinates: (x + 0.5, kH - y - 0.5); inside iff gx + gy < kW.
      const double gx = x + 0.5, gy = kH - y - 0.5;
      if (std::abs(gx + gy - kW) < 1.0) continue;  // edge pixels: rasterisation rule, skip
      const bool inside = gx + gy < kW;
      const Rgba8 p = img.at(x, y);
      const bool red = p.r == 255 && p.g == 0 && p.b == 0;
      const bool black = p.r == 0 && p.g == 0 && p.b == 0;
      if (inside ? !red : !black) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
  // The image's bottom-left is red and its top-right black: image row 0 is GL's top row.
  EXPECT_EQ(img.at(1, kH - 2).r, 255);
  EXPECT_EQ(img.at(kW - 2, 1).r, 0);
}

TEST(GlContext, RejectsNonPositiveSize) {
  EXPECT_THROW(GlContext::Create(0, 10), RunError);
}

}  // namespace
}  // namespace adt::render
