// Analytic trajectories and small statistics helpers shared by the sim/gnss tests.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "core/types.h"

namespace adt::gnss::testing {

// Four antennas on a straight truck (1 -> 2 front, 3 -> 4 rear), heading east, moving east at
// speed_mps from the origin. speed 0 gives a static truck.
inline TruthSample StraightTruth(double t_sec, double speed_mps) {
  TruthSample s;
  s.t_sec = t_sec;
  const Eigen::Vector3d p_WJ_W(speed_mps * t_sec, 0.0, 0.0);
  const double x[kNumAntennas] = {0.6, 3.4, -5.6, -1.4};
  for (int i = 0; i < kNumAntennas; ++i) s.p_WA_W[i] = p_WJ_W + Eigen::Vector3d(x[i], 0.0, 3.5);
  s.p_WC_W = p_WJ_W;
  s.v_WF_W = Eigen::Vector3d(speed_mps, 0.0, 0.0);
  s.speed_mps = speed_mps;
  return s;
}

inline double Mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

inline double StdDev(const std::vector<double>& x) {
  const double m = Mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

// Sample autocorrelation at lag k samples.
inline double AutoCorrelation(const std::vector<double>& x, std::size_t k) {
  const double m = Mean(x);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    den += (x[i] - m) * (x[i] - m);
    if (i + k < x.size()) num += (x[i] - m) * (x[i + k] - m);
  }
  return num / den;
}

inline double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = Mean(a), mb = Mean(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// Standard error of the sample sigma of an AR(1) series with step correlation phi, n samples
// (var(s^2)/sigma^4 = 2 (1 + phi^2) / ((1 - phi^2) n), delta method for s).
inline double SigmaStdErrorAr1(double sigma, double phi, std::size_t n) {
  return sigma * 0.5 * std::sqrt(2.0 * (1.0 + phi * phi) / ((1.0 - phi * phi) * static_cast<double>(n)));
}

// Bartlett's standard error of the lag-k autocorrelation of an AR(1) series.
inline double AutoCorrStdErrorAr1(double phi, std::size_t k, std::size_t n) {
  const double p2k = std::pow(phi, 2.0 * static_cast<double>(k));
  const double v = ((1.0 + phi * phi) * (1.0 - p2k) / (1.0 - phi * phi) - 2.0 * static_cast<double>(k) * p2k) /
                   static_cast<double>(n);
  return std::sqrt(v);
}

}  // namespace adt::gnss::testing
