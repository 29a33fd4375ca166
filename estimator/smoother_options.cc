#include "estimator/smoother_options.h"

#include <algorithm>

namespace adt::est {

bool SmootherOptions::IsValid(std::string* why) const {
  for (double x : {accel_psd_h_m2ps3, accel_psd_v_m2ps3, initial_velocity_sigma_mps, clas_correlated_sigma_h_m,
                   clas_correlated_sigma_v_m, clas_white_sigma_h_m, clas_white_sigma_v_m, clas_moving_common_factor,
                   clas_moving_independent_factor, clas_moving_speed_mps, clas_common_tau_h_sec, clas_common_tau_v_sec,
                   clas_antenna_tau_sec, speed_window_sec, window_sec, step_tolerance_m, front_axle_from_joint_m,
                   rear_axle_from_joint_m}) {
    if (!(x > 0.0) || !(x < 1e12)) {
      *why = "smoother: sigmas, densities, times and tolerances must be positive and finite";
      return false;
    }
  }
  if (!(nonholonomic_sigma_mps >= 0.0) || !(nonholonomic_sigma_mps < 1e12) || !(accel_psd_along_m2ps3 >= 0.0) ||
      !(accel_psd_along_m2ps3 < 1e12)) {
    *why = "smoother: nonholonomic_sigma_mps and accel_psd_along_m2ps3 must be >= 0 and finite";
    return false;
  }
  if (fixed_lag_iterations < 1 || max_iterations < 1) {
    *why = "smoother: iteration counts must be >= 1";
    return false;
  }
  return true;
}

double ClasSharedOfCorrelated(double shared_of_total, double correlated_sigma_m, double white_sigma_m) {
  const double ratio = white_sigma_m / correlated_sigma_m;
  return std::clamp(shared_of_total * (1.0 + ratio * ratio), 0.0, 1.0 - 1e-6);
}

ClasFractions ClasErrorFractions(const SmootherOptions& o, double shared, double speed_mps) {
  // The emulator's variance split (sim/gnss/gnss_emulator.cc, CLAS block), multipath scale 1.
  const double moving = speed_mps > 0.0 ? std::min(speed_mps / o.clas_moving_speed_mps, 1.0) : 0.0;
  const double k_common = 1.0 + (o.clas_moving_common_factor - 1.0) * moving;
  const double k_antenna = 1.0 + (o.clas_moving_independent_factor - 1.0) * moving;
  ClasFractions f;
  for (int axis = 0; axis < 3; ++axis) {
    const double corr = axis < 2 ? o.clas_correlated_sigma_h_m : o.clas_correlated_sigma_v_m;
    const double white = axis < 2 ? o.clas_white_sigma_h_m : o.clas_white_sigma_v_m;
    const double c = k_common * k_common * shared * corr * corr;
    const double a = k_antenna * k_antenna * (1.0 - shared) * corr * corr;
    const double w = k_antenna * k_antenna * white * white;
    const double total = c + a + w;
    f.common(axis) = c / total;
    f.antenna(axis) = a / total;
    f.white(axis) = w / total;
  }
  return f;
}

}  // namespace adt::est
