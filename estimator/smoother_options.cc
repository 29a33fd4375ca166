#include "estimator/smoother_options.h"

#include <algorithm>

namespace adt::est {

bool SmootherOptions::IsValid(std::string* why) const {
  for (double x : {accel_psd_h_m2ps3, accel_psd_v_m2ps3, initial_velocity_sigma_mps, clas_correlated_sigma_h_m,
                   clas_correlated_sigma_v_m, clas_white_sigma_h_m, clas_white_sigma_v_m, clas_moving_common_factor_h,
                   clas_moving_common_factor_v, clas_moving_independent_factor_h, clas_moving_independent_factor_v, clas_moving_speed_mps, clas_common_tau_h_sec, clas_common_tau_v_sec,
                   clas_antenna_tau_sec, speed_window_sec, window_sec, step_tolerance_m, front_axle_from_joint_m,
                   rear_axle_from_joint_m, moving_base_tau_sec, body_roll_residual_sigma_rad,
                   body_roll_max_residual_ratio}) {
    if (!(x > 0.0) || !(x < 1e12)) {
      *why = "smoother: sigmas, densities, times and tolerances must be positive and finite";
      return false;
    }
  }
  for (double x : {nonholonomic_sigma_mps, accel_psd_along_m2ps3, acceleration_persistence_sec,
                   axle_slip_gain_sigma_s2pm, body_roll_gain_sigma_radpmps2}) {
    if (!(x >= 0.0) || !(x < 1e12)) {
      *why = "smoother: nonholonomic_sigma_mps, accel_psd_along_m2ps3, acceleration_persistence_sec, "
             "axle_slip_gain_sigma_s2pm and body_roll_gain_sigma_radpmps2 must be >= 0 and finite";
      return false;
    }
  }
  if (!(moving_base_correlated_fraction >= 0.0 && moving_base_correlated_fraction <= 1.0)) {
    *why = "smoother: moving_base_correlated_fraction must be in [0, 1]";
    return false;
  }
  if (fixed_lag_iterations < 1 || max_iterations < 1 || motion_relinearisations < 0) {
    *why = "smoother: iteration counts must be >= 1 (motion_relinearisations >= 0)";
    return false;
  }
  return true;
}

double ClasSharedOfCorrelated(double shared_of_total, double correlated_sigma_m, double white_sigma_m) {
  return std::min(SharedFractionOfCorrelated(shared_of_total, correlated_sigma_m, white_sigma_m), 1.0 - 1e-6);
}

ClasFractions ClasErrorFractions(const SmootherOptions& o, double shared, double speed_mps) {
  const double moving = speed_mps > 0.0 ? std::min(speed_mps / o.clas_moving_speed_mps, 1.0) : 0.0;
  const ClasErrorModel h{o.clas_correlated_sigma_h_m, shared, o.clas_white_sigma_h_m, o.clas_moving_common_factor_h,
                         o.clas_moving_independent_factor_h};
  const ClasErrorModel v{o.clas_correlated_sigma_v_m, shared, o.clas_white_sigma_v_m, o.clas_moving_common_factor_v,
                         o.clas_moving_independent_factor_v};
  ClasFractions f;
  for (int axis = 0; axis < 3; ++axis) {
    const ClasVarianceSplit split = SplitClasVariance(axis < 2 ? h : v, moving);
    f.common(axis) = split.common_m2 / split.total_m2();
    f.antenna(axis) = split.antenna_m2 / split.total_m2();
    f.white(axis) = split.white_m2 / split.total_m2();
  }
  return f;
}

}  // namespace adt::est
