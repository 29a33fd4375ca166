// Axis tick generation: "nice" 1-2-5 steps that cover a data range, and decade ticks for log
// axes, with labels formatted to the step's precision (so 0.25-spaced ticks read "0.25", not
// "0.250000"). Pure functions, tested directly.
//
// Usage:
//   Ticks t = NiceTicks(-0.13, 0.87, 6);  // t.lo = -0.2, t.hi = 1.0, step 0.2, labels "-0.2".."1.0"
#pragma once

#include <string>
#include <vector>

namespace adt::render {

struct Ticks {
  double lo = 0.0;    // axis start: the first tick, at or below the data minimum
  double hi = 1.0;    // axis end: the last tick, at or above the data maximum
  double step = 1.0;  // 1, 2 or 5 times a power of ten (log axes: 1 decade)
  std::vector<double> values;
  std::vector<std::string> labels;
};

// Ticks on a linear axis covering [data_lo, data_hi] with at most `max_ticks` (>= 3) ticks, the
// smallest 1-2-5 step that fits. A degenerate or reversed range is widened around its value;
// non-finite input gives the ticks of [0, 1].
Ticks NiceTicks(double data_lo, double data_hi, int max_ticks = 7);

// Decade ticks 10^k covering [data_lo, data_hi] (both > 0; smaller values are clamped to 1e-12).
Ticks LogTicks(double data_lo, double data_hi);

// Text of a tick value for a given step: as many decimals as the step needs, no "-0".
std::string FormatTick(double value, double step);

}  // namespace adt::render
