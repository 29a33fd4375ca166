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

// Distributions for confidence intervals and tests of means (closed forms: the t CDF through the
// regularised incomplete beta function, quantiles by bisection to 1e-12).
double NormalCdf(double x);
double NormalQuantile(double p);                   // p in (0, 1)
double StudentTCdf(double t, double dof);          // dof > 0
double StudentTQuantile(double p, double dof);     // p in (0, 1), dof > 0

// Mean of a sample with a two-sided t interval at `level` (Student, n - 1 dof). For n < 2 the
// interval is unknown (lo = hi = NaN). NaNs must be filtered out by the caller.
struct MeanInterval {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;         // sample standard deviation (n - 1)
  double half_width = 0.0;  // NaN for n < 2
  double lo = 0.0;
  double hi = 0.0;
};
MeanInterval ComputeMeanInterval(std::span<const double> values, double level = 0.95);

}  // namespace adt
