#include "core/stats.h"

#include <algorithm>
#include <cmath>

namespace adt {

namespace {
// Type-7 percentile from the order statistics lo = floor(q (n - 1)) and lo + 1, found by
// selection (O(n)) instead of a whole sort: the run's metrics take two percentiles of every error
// series, and sorting them was ~2 % of a run. The same two values as the sorted sample's, so the
// same result. Reorders `values`.
double PercentileBySelection(std::vector<double>& values, double q) {
  const double h = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const auto at_lo = values.begin() + static_cast<std::ptrdiff_t>(lo);
  std::nth_element(values.begin(), at_lo, values.end());
  const double v_lo = *at_lo;
  // Everything after lo is >= v_lo: its least element is order statistic lo + 1.
  const double v_hi = hi == lo ? v_lo : *std::min_element(at_lo + 1, values.end());
  return v_lo + (h - static_cast<double>(lo)) * (v_hi - v_lo);
}
}  // namespace

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  return PercentileBySelection(values, q);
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
  std::vector<double> work(values.begin(), values.end());
  s.p50 = PercentileBySelection(work, 0.5);
  s.p95 = PercentileBySelection(work, 0.95);
  return s;
}

void RunningStats::Add(double x) {
  ++n_;
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_ += delta * (x - mean_);
}

}  // namespace adt

namespace adt {

namespace {

// Continued fraction of the regularised incomplete beta function (modified Lentz).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 1000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return h;
}

double RegularisedIncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

// Inverse of a monotone CDF by bisection on [lo, hi].
template <typename Cdf>
double Bisect(Cdf cdf, double p, double lo, double hi) {
  for (int i = 0; i < 200 && hi - lo > 1e-12 * std::max(1.0, std::abs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) return std::nan("");
  return Bisect(NormalCdf, p, -40.0, 40.0);
}

double StudentTCdf(double t, double dof) {
  if (!(dof > 0.0)) return std::nan("");
  const double tail = 0.5 * RegularisedIncompleteBeta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) return std::nan("");
  double hi = 1.0;
  while (StudentTCdf(hi, dof) < std::max(p, 1.0 - p) && hi < 1e12) hi *= 2.0;
  return Bisect([dof](double t) { return StudentTCdf(t, dof); }, p, -hi, hi);
}

MeanInterval ComputeMeanInterval(std::span<const double> values, double level) {
  MeanInterval m;
  m.n = values.size();
  RunningStats running;
  for (double v : values) running.Add(v);
  m.mean = m.n > 0 ? running.mean() : std::nan("");
  m.std = std::sqrt(running.variance());
  if (m.n < 2) {
    m.half_width = m.lo = m.hi = std::nan("");
    return m;
  }
  const double n = static_cast<double>(m.n);
  m.half_width = StudentTQuantile(0.5 + 0.5 * level, n - 1.0) * m.std / std::sqrt(n);
  m.lo = m.mean - m.half_width;
  m.hi = m.mean + m.half_width;
  return m;
}

}  // namespace adt
