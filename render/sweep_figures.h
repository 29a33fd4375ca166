// Figures of a sweep (drawn by `adtbench merge`): a metric against one parameter, one line per
// method with the spread over repetitions as a band; and a heat map of a metric over two
// parameters.
#pragma once

#include <string>
#include <vector>

#include "render/image.h"

namespace adt::render {

struct SweepSeries {
  std::string label;         // method name
  std::vector<double> mean;  // per x value; NaN where no run succeeded
  std::vector<double> lo;    // min over repetitions
  std::vector<double> hi;    // max over repetitions
};

struct SweepLinePlot {
  std::string title;
  std::string x_label;  // parameter key
  std::vector<double> x;
  std::string y_label;  // metric with unit
  std::vector<SweepSeries> series;
};

struct SweepHeatMap {
  std::string title;
  std::string x_label;
  std::vector<std::string> x_values;
  std::string y_label;
  std::vector<std::string> y_values;
  std::vector<std::vector<double>> values;  // [y][x], NaN where missing
};

// Throws InputError when the series lengths do not match x.
Image RenderSweepLinePlot(const SweepLinePlot& plot, int width_px = 1200, int height_px = 750);
Image RenderSweepHeatMap(const SweepHeatMap& map, int width_px = 1200, int height_px = 800);

}  // namespace adt::render
