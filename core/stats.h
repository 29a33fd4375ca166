// Summary statistics of a sample, computed exactly (percentiles from the sorted sample with
// linear interpolation between order statistics, never mean + k*sigma).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace adt {

struct SampleStats {
  std::size_t count = 0;
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n - 1); 0 for fewer than two values
  double rms = 0.0;
  double p50 = 0.0;
  double p95 = 0.0;
  double max_abs = 0.0;
};

// Statistics of `values` (NaNs must be filtered out by the caller). Empty input gives count 0.
SampleStats ComputeStats(std::span<const double> values);
// Percentile q in [0, 1] of an unsorted sample (type-7 / linear interpolation).
double Percentile(std::vector<double> values, double q);

// Streaming mean/variance (Welford) for long runs where storing every value is not needed.
class RunningStats {
 public:
  void Add(double x);
  std::size_t count() const { return n_; }
  double mean() const { return mean_; }
  double variance() const { return n_ > 1 ? m2_ / static_cast<double>(n_ - 1) : 0.0; }

 private:
  std::size_t n_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
};

}  // namespace adt
