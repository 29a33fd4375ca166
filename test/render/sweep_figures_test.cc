#include "render/sweep_figures.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "render/figure.h"

namespace adt::render {
namespace {

int CountColour(const Image& img, const Colour& c, int tolerance) {
  const Rgba8 want = c.ToRgba8();
  int n = 0;
  for (const auto& p : img.pixels) {
    n += std::abs(p.r - want.r) <= tolerance && std::abs(p.g - want.g) <= tolerance && std::abs(p.b - want.b) <= tolerance;
  }
  return n;
}

TEST(SweepFigures, LinePlotDrawsEachMethodInItsColour) {
  SweepLinePlot plot;
  plot.title = "t";
  plot.x_label = "x";
  plot.y_label = "y";
  plot.x = {0, 1, 2, 3};
  plot.series.push_back({"a", {1, 2, 3, 4}, {0.5, 1.5, 2.5, 3.5}, {1.5, 2.5, 3.5, 4.5}});
  const Image with_one = RenderSweepLinePlot(plot);
  EXPECT_GT(CountColour(with_one, MethodColour(0), 10), 200);
  EXPECT_EQ(CountColour(with_one, MethodColour(1), 10), 0);
  plot.series.push_back({"b", {4, 3, 2, 1}, {4, 3, 2, 1}, {4, 3, 2, 1}});
  const Image with_two = RenderSweepLinePlot(plot);
  EXPECT_GT(CountColour(with_two, MethodColour(1), 10), 200);
  plot.series[1].mean.pop_back();
  EXPECT_THROW(RenderSweepLinePlot(plot), InputError);
}

TEST(SweepFigures, HeatMapColoursCellsByValue) {
  SweepHeatMap map;
  map.title = "t";
  map.x_label = "x";
  map.y_label = "y";
  map.x_values = {"a", "b"};
  map.y_values = {"1", "2"};
  map.values = {{0.0, 1.0}, {2.0, 3.0}};
  const Image img = RenderSweepHeatMap(map, 800, 600);
  // The largest value is drawn in the top of the ramp (yellow), the smallest in its bottom (purple).
  EXPECT_GT(CountColour(img, FromRgb(253, 231, 37), 3), 10000);
  EXPECT_GT(CountColour(img, FromRgb(68, 1, 84), 3), 10000);
  map.values[1].pop_back();
  EXPECT_THROW(RenderSweepHeatMap(map), InputError);
}

}  // namespace
}  // namespace adt::render
