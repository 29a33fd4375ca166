#include "render/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace adt::render {

std::string FormatTick(double value, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 12);
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0.0" from rounding
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

Ticks NiceTicks(double data_lo, double data_hi, int max_ticks) {
  max_ticks = std::max(max_ticks, 3);  // a range around zero needs three
  if (!std::isfinite(data_lo) || !std::isfinite(data_hi)) {
    data_lo = 0.0;
    data_hi = 1.0;
  }
  if (data_hi < data_lo) std::swap(data_lo, data_hi);
  if (data_hi - data_lo <= 1e-12 * std::max(1.0, std::abs(data_lo))) {
    const double half = std::abs(data_lo) > 0.0 ? 0.1 * std::abs(data_lo) : 0.5;
    data_lo -= half;
    data_hi += half;
  }
  const double range = data_hi - data_lo;
  double decade = std::pow(10.0, std::floor(std::log10(range / (max_ticks - 1))));
  Ticks t;
  bool found = false;
  for (int guard = 0; guard < 8 && !found; ++guard, decade *= 10.0) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double step = m * decade;
      // A tiny tolerance keeps data that sits exactly on a tick from adding an interval.
      double first = std::floor(data_lo / step + 1e-9);
      double last = std::ceil(data_hi / step - 1e-9);
      // Far from zero the quotient's rounding can exceed the tolerance: make sure we cover.
      if (first * step > data_lo + 1e-9 * range) first -= 1.0;
      if (last * step < data_hi - 1e-9 * range) last += 1.0;
      if (last - first + 1 <= max_ticks) {
        t.step = step;
        t.lo = first * step;
        t.hi = last * step;
        found = true;
        break;
      }
    }
  }
  const int n = static_cast<int>(std::lround((t.hi - t.lo) / t.step)) + 1;
  for (int i = 0; i < n; ++i) {
    const double v = t.lo + i * t.step;
    t.values.push_back(v);
    t.labels.push_back(FormatTick(v, t.step));
  }
  return t;
}

Ticks LogTicks(double data_lo, double data_hi) {
  data_lo = std::max(data_lo, 1e-12);
  data_hi = std::max(data_hi, data_lo);
  int k0 = static_cast<int>(std::floor(std::log10(data_lo) + 1e-9));
  int k1 = static_cast<int>(std::ceil(std::log10(data_hi) - 1e-9));
  if (k1 <= k0) k1 = k0 + 1;
  Ticks t;
  t.step = 1.0;
  t.lo = std::pow(10.0, k0);
  t.hi = std::pow(10.0, k1);
  for (int k = k0; k <= k1; ++k) {
    const double v = std::pow(10.0, k);
    t.values.push_back(v);
    char buf[32];
    if (k >= -4 && k <= 4) {
      std::snprintf(buf, sizeof(buf), "%.*f", std::max(0, -k), v);
    } else {
      std::snprintf(buf, sizeof(buf), "1e%d", k);
    }
    t.labels.push_back(buf);
  }
  return t;
}

}  // namespace adt::render
