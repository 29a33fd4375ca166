#include "render/figure.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adt::render {
namespace {

bool Near(const Rgba8& p, const Colour& c, int tol) { return ColourDistance(p, c.ToRgba8()) <= tol; }

// A horizontal data line y = 0.5 over x in [0, 10] must land on the pixel row Axes::Y(0.5), in
// the line's colour, from X(0) to X(10), and nowhere else in that colour.
TEST(Axes, KnownLineLandsOnExpectedPixels) {
  Canvas canvas(400, 300);
  canvas.set_draw_text(false);
  Axes ax(canvas, {0, 0, 400, 300}, {0.0, 10.0, "x [m]"}, {0.0, 1.0, "y [m]"});
  ax.DrawFrame();
  // A 3-px line centred on a pixel centre: the centre row is fully covered.
  const double y_px = ax.Y(0.5);
  ax.Line({0.0, 2.0, 10.0}, {0.5, 0.5, 0.5}, {kBlue, 3.0});
  const Image img = canvas.ToImage();
  const int row = static_cast<int>(std::floor(y_px));
  const int x0 = static_cast<int>(std::ceil(ax.X(0.0))) + 2, x1 = static_cast<int>(std::floor(ax.X(10.0))) - 2;
  ASSERT_LT(x0, x1);
  for (int x = x0; x <= x1; ++x) EXPECT_TRUE(Near(img.at(x, row), kBlue, 40)) << x;
  // No blue more than 3 px away from the line.
  int stray = 0;
  for (int y = 0; y < img.height; ++y) {
    if (std::abs(y + 0.5 - y_px) < 3.0) continue;
    for (int x = 0; x < img.width; ++x) stray += Near(img.at(x, y), kBlue, 40) ? 1 : 0;
  }
  EXPECT_EQ(stray, 0);
}

TEST(Axes, DataToPixelMappingIsLinearAndExpandsToTicks) {
  Canvas canvas(500, 400);
  Axes ax(canvas, {0, 0, 500, 400}, {0.3, 9.7, "x"}, {-0.9, 0.8, "y"});
  EXPECT_DOUBLE_EQ(ax.x_lo(), ax.x_ticks().lo);
  EXPECT_LE(ax.x_lo(), 0.3);
  EXPECT_GE(ax.x_hi(), 9.7);
  EXPECT_NEAR(ax.X(ax.x_lo()), ax.plot_rect().x, 1e-9);
  EXPECT_NEAR(ax.X(ax.x_hi()), ax.plot_rect().right(), 1e-9);
  EXPECT_NEAR(ax.Y(ax.y_lo()), ax.plot_rect().bottom(), 1e-9);  // data y up, pixels down
  EXPECT_NEAR(ax.Y(ax.y_hi()), ax.plot_rect().y, 1e-9);
  // The tick labels cover the data range with the values they name.
  EXPECT_EQ(ax.y_ticks().labels.front(), FormatTick(ax.y_lo(), ax.y_ticks().step));
  EXPECT_LE(std::stod(ax.y_ticks().labels.front()), -0.9);
  EXPECT_GE(std::stod(ax.y_ticks().labels.back()), 0.8);
}

TEST(Axes, EqualAspectGivesEqualPixelsPerMetre) {
  Canvas canvas(800, 400);
  Axes ax(canvas, {0, 0, 800, 400}, {0.0, 10.0, "e"}, {0.0, 10.0, "n"});
  ax.SetEqualAspect();
  const double px_per_m_x = (ax.X(10.0) - ax.X(0.0)) / 10.0, px_per_m_y = (ax.Y(0.0) - ax.Y(10.0)) / 10.0;
  EXPECT_NEAR(px_per_m_x, px_per_m_y, 1e-9);
  EXPECT_LE(ax.x_lo(), 0.0);
  EXPECT_GE(ax.x_hi(), 10.0);
}

TEST(Axes, NaNBreaksTheLine) {
  Canvas canvas(300, 200);
  canvas.set_draw_text(false);
  Axes ax(canvas, {0, 0, 300, 200}, {0.0, 10.0, ""}, {0.0, 1.0, ""});
  ax.DrawFrame();
  ax.Line({0, 3, 4, 6, 7, 10}, {0.5, 0.5, std::nan(""), std::nan(""), 0.5, 0.5}, {kVermillion, 3.0});
  const Image img = canvas.ToImage();
  const int row = static_cast<int>(std::floor(ax.Y(0.5)));
  EXPECT_TRUE(Near(img.at(static_cast<int>(ax.X(1.5)), row), kVermillion, 40));
  EXPECT_TRUE(Near(img.at(static_cast<int>(ax.X(8.5)), row), kVermillion, 40));
  EXPECT_FALSE(Near(img.at(static_cast<int>(ax.X(5.0)), row), kVermillion, 100));  // the gap
}

TEST(DecimateMinMax, KeepsSpikesAndBoundsPointsPerColumn) {
  std::vector<PointPx> pts;
  for (int i = 0; i < 10000; ++i) pts.push_back({i / 100.0, std::sin(i * 0.37)});  // 100 pts per column
  pts[5050].y = 42.0;   // a one-sample spike
  pts[7070].y = -17.0;
  const std::vector<PointPx> out = DecimateMinMax(pts);
  EXPECT_LE(out.size(), 4u * 100u);
  double y_max = -1e9, y_min = 1e9;
  for (const auto& p : out) y_max = std::max(y_max, p.y), y_min = std::min(y_min, p.y);
  EXPECT_DOUBLE_EQ(y_max, 42.0);
  EXPECT_DOUBLE_EQ(y_min, -17.0);
  // Order preserved, endpoints kept.
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_GE(out[i].x, out[i - 1].x);
  EXPECT_DOUBLE_EQ(out.front().x, pts.front().x);
  EXPECT_DOUBLE_EQ(out.back().x, pts.back().x);
}

TEST(Canvas, TextIsDrawnAntiAliasedAndCanBeDisabled) {
  Canvas on(200, 60), off(200, 60);
  off.set_draw_text(false);
  for (Canvas* c : {&on, &off}) c->Text("Heading 12.3 deg", 10, 30, HAlign::kLeft, VAlign::kMiddle, 1.2);
  const Image a = on.ToImage(), b = off.ToImage();
  int dark = 0, grey = 0;
  for (const Rgba8& p : a.pixels) {
    if (p.r < 60) ++dark;
    if (p.r >= 60 && p.r < 200) ++grey;  // intermediate coverage: anti-aliased edges
  }
  EXPECT_GT(dark, 50);
  EXPECT_GT(grey, 20);
  for (const Rgba8& p : b.pixels) ASSERT_EQ(p, (Rgba8{255, 255, 255, 255}));
}

TEST(Palette, MethodColoursAreDistinct) {
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      EXPECT_GT(ColourDistance(MethodColour(i).ToRgba8(), MethodColour(j).ToRgba8()), 40) << i << " " << j;
    }
  }
}

}  // namespace
}  // namespace adt::render
