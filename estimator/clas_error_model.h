#pragma once
// The CLAS error model the estimator's covariances and the smoother's bias states assume: the
// emulator's kind (sim/gnss/gnss_options.h), one axis at a time, and the default scenarios'
// calibration of it. One definition, so the estimator's shared fractions and the smoother's bias
// sigmas cannot drift apart.

namespace adt::est {

// One axis of a CLAS error model of the emulator's kind (sim/gnss/gnss_options.h): a common
// Gauss-Markov error shared by all antennas + a per-antenna one + white noise. The correlated
// variance is split shared / per antenna; moving, the common sd grows by k_c and the per-antenna
// variance becomes sigma^2 (scale^2 + k_i^2 - 1) (k = 1 + (factor - 1) * moving, moving =
// min(speed / moving speed, 1), scale the antenna's site multipath); white noise does not grow.
struct ClasErrorModel {
  double correlated_sigma_m = 0.0;
  double shared_fraction = 0.0;  // of the correlated variance (not of the total)
  double white_sigma_m = 0.0;
  double moving_common_factor = 1.0;
  double moving_independent_factor = 1.0;
};
// Its variances (m^2) for one antenna at one speed.
struct ClasVarianceSplit {
  double common_m2 = 0.0;
  double antenna_m2 = 0.0;
  double white_m2 = 0.0;
  constexpr double total_m2() const { return common_m2 + antenna_m2 + white_m2; }
  // Common share of the total variance: what EstimatorOptions::clas_shared_fraction* mean.
  constexpr double SharedFraction() const { return total_m2() > 0.0 ? common_m2 / total_m2() : 0.0; }
};
constexpr ClasVarianceSplit SplitClasVariance(const ClasErrorModel& m, double moving, double multipath_scale = 1.0) {
  const double c2 = m.correlated_sigma_m * m.correlated_sigma_m;
  const double kc = 1.0 + (m.moving_common_factor - 1.0) * moving;
  const double ki = 1.0 + (m.moving_independent_factor - 1.0) * moving;
  const double growth2 = ki * ki - 1.0 + multipath_scale * multipath_scale;
  ClasVarianceSplit s;
  s.common_m2 = m.shared_fraction * c2 * kc * kc;
  s.antenna_m2 = (1.0 - m.shared_fraction) * c2 * (growth2 > 0.0 ? growth2 : 0.0);
  s.white_m2 = m.white_sigma_m * m.white_sigma_m;
  return s;
}
// The inverse for a standing antenna of multipath scale 1: the share of the correlated variance
// that gives `shared_of_total` of the total (the smoother's clas_shared_fraction from the
// estimator's clas_shared_fraction), clamped to [0, 1].
constexpr double SharedFractionOfCorrelated(double shared_of_total, double correlated_sigma_m, double white_sigma_m) {
  const double c2 = correlated_sigma_m * correlated_sigma_m;
  if (!(c2 > 0.0)) return 0.0;
  const double f = shared_of_total * (c2 + white_sigma_m * white_sigma_m) / c2;
  return f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
}
// The horizontal CLAS calibration of the default scenarios (scenarios/figure8.yaml and
// static.yaml, gnss.clas; white noise the emulator's default). The estimator's default shared
// fractions are derived from it (a test compares it with the scenario files). The estimator has
// one fraction per factor for all three axes: the horizontal one, because heading and
// articulation are horizontal (the vertical share is higher when moving, 0.95 against 0.36: the
// reported vertical variance of the control point is then too small by about half).
inline constexpr ClasErrorModel kDefaultScenarioClasHorizontal{0.0240, 0.977, 0.002, 1.0, 8.6};
// The vertical calibration of the same scenarios (correlated_sigma_v_m, the shared fraction is
// one for all axes, white noise the emulator's default, moving_common_factor_v /
// moving_independent_factor_v).
inline constexpr ClasErrorModel kDefaultScenarioClasVertical{0.033, 0.977, 0.004, 0.83, 1.0};

}  // namespace adt::est
