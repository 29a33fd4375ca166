#include "core/stats.h"

#include <algorithm>
#include <cmath>

namespace adt {

namespace {
double PercentileOfSorted(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}
}  // namespace

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return PercentileOfSorted(values, q);
}

SampleStats ComputeStats(std::span<const double> values) {
  SampleStats s;
  s.count = values.size();
  if (values.empty()) return s;
  RunningStats running;
  double sum_sq = 0.0;
  for (double v : values) {
    running.Add(v);
    sum_sq += v * v;
    s.max_abs = std::max(s.max_abs, std::abs(v));
  }
  s.mean = running.mean();
  s.std = std::sqrt(running.variance());
  s.rms = std::sqrt(sum_sq / static_cast<double>(values.size()));
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  s.p50 = PercentileOfSorted(sorted, 0.5);
  s.p95 = PercentileOfSorted(sorted, 0.95);
  return s;
}

void RunningStats::Add(double x) {
  ++n_;
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_ += delta * (x - mean_);
}

}  // namespace adt
