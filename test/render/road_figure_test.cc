#include "render/road_figure.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "render/image.h"

namespace adt::render {
namespace {

TEST(RoadFigureTest, FlagSpansCoverExactlyTheFlaggedEpochs) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5};
  const std::vector<char> f = {0, 1, 1, 0, 1, 1};
  const auto spans = FlagSpans(t, f);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0], std::make_pair(1.0, 3.0));  // up to the next epoch
  EXPECT_EQ(spans[1], std::make_pair(4.0, 5.0));  // the last one ends at the last time
  EXPECT_TRUE(FlagSpans(t, std::vector<char>(6, 0)).empty());
}

// The figure is written and its data show: the route, corridors and series colour more pixels
// than the same figure with no data (frame, grid and labels only).
TEST(RoadFigureTest, WritesANonBlankPng) {
  RoadFigureData d;
  for (int i = 0; i < 600; ++i) {
    const double a = 2 * M_PI * i / 600;
    d.route_W.emplace_back(20 * std::cos(a), 20 * std::sin(a));
  }
  d.closed = true;
  d.corridor_half_widths_m = {1, 2};
  for (int k = 0; k < 200; ++k) {
    d.t_sec.push_back(0.1 * k);
    d.front_xte_m.push_back(0.5 * std::sin(0.1 * k));
    d.rear_xte_m.push_back(0.4 * std::sin(0.1 * k));
    d.p_front_W.push_back(d.route_W[k] * 1.01);
    d.fault.push_back(k > 50 && k < 80);
    d.reacting.push_back(k > 60 && k < 90);
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / ("adt_road_figure_" + std::to_string(::getpid()) + ".png")).string();
  auto coloured_fraction = [&](const RoadFigureData& data) {
    WriteRoadFigure(data, path);
    const Image img = ReadPng(path);
    EXPECT_EQ(img.width, 1400);
    std::size_t coloured = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        const Rgba8& p = img.at(x, y);
        if (!(p.r > 240 && p.g > 240 && p.b > 240)) ++coloured;
      }
    }
    return static_cast<double>(coloured) / (static_cast<double>(img.width) * img.height);
  };
  const double with_data = coloured_fraction(d);
  RoadFigureData empty;
  empty.route_W = {{-20, -20}, {20, 20}};
  const double without = coloured_fraction(empty);
  EXPECT_GT(with_data, without + 0.01) << with_data << " vs " << without;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace adt::render
