// Options of the smoothers (smoother.h): the motion prior, the CLAS bias processes, the window of
// the fixed-lag smoother and the solver tolerances.
//
// CLAS error model of the smoother (per axis, H = E and N, V = U), the emulator's own structure:
//   CLAS_i = x_i + b_common + b_i + white_i,
// b_common and b_i first-order Gauss-Markov processes (b[k+1] = phi b[k] + w, phi = exp(-dt/tau),
// var(w) = (1 - phi^2) sigma^2). The split of the reported variance into common / per-antenna /
// white is the one CLAS error model (clas_error_model.h) with the default scenarios' calibration
// (kDefaultScenarioClasHorizontal / Vertical): correlated sigma 2.40 cm H / 3.3 cm V, its common
// share derived from EstimatorOptions::clas_shared_fraction (ClasSharedOfCorrelated), white
// 2 / 4 mm not growing when moving; moving: common x1.0 H / x0.83 V, per-antenna x8.6 H / x1.0 V
// at 1 m/s and above; taus 30 s common and per antenna. Only the fractions are used: the sigmas
// of each epoch are those fractions of the reported covariance, so a scenario that scales CLAS
// keeps the bias states honest up to the changed fractions; set the keys to the scenario's
// numbers to match them exactly.
//
// Usage:
//   adt::est::SmootherOptions s;            // defaults: the emulator's calibration
//   s.window_sec = 2.0;
//   std::string why;
//   if (!s.IsValid(&why)) throw adt::InputError(why);
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/fields.h"
#include "estimator/clas_error_model.h"

namespace adt::est {

struct SmootherOptions {
  // Motion prior: each antenna at constant velocity driven by white acceleration of this power
  // spectral density (m^2/s^3). An ADT on a 20 m figure-8 at 2.8 m/s turns with 0.4 m/s^2 and
  // reverses it within ~3 s: q ~ (0.8 m/s^2)^2 / 3 s ~ 0.2 horizontally; the ground is flat-ish.
  double accel_psd_h_m2ps3 = 0.2;  // with truck motion: across the heading
  double accel_psd_v_m2ps3 = 0.02;
  double initial_velocity_sigma_mps = 20.0;  // weak prior on the first state's velocity
  // Truck motion: the velocities turn with their section's yaw rate (constant speed and yaw rate)
  // and the white acceleration along the section's heading has this PSD; accel_psd_h_m2ps3 is
  // then the one across it (yaw-rate changes). The emulated truck's speed wanders with a PSD of
  // ~4e-5 m^2/s^3 on the figure-8 (measured from truth, 1-30 s lags); 1e-3 leaves room for a
  // driver. 0: the isotropic constant-velocity model (accel_psd_h on both horizontal axes).
  double accel_psd_along_m2ps3 = 1e-3;
  // A white acceleration of PSD q lets the speed drift by sqrt(q T) over T, far less than a driver's
  // acceleration a over a few seconds (a start from rest: 1 m/s^2 for 3 s). With truck motion the
  // along-heading PSD is accel_psd_along + a^2 * acceleration_persistence_sec, a the acceleration
  // of the per-epoch solution's mean antenna position (0.5 s differences; the fixed lag the
  // largest over the last second, the batch the largest within 0.5 s of the transition).
  // 0: the fixed accel_psd_along_m2ps3.
  double acceleration_persistence_sec = 2.0;
  // Articulated kinematics: the axle point of each section (front axle l_f ahead of the joint,
  // rear bogie centre l_r behind it, on the section's centreline) moves without lateral velocity
  // up to this sigma (tyre slip). 0 switches the factor off.
  double nonholonomic_sigma_mps = 0.05;
  // Tyre slip: each axle point's lateral velocity is k u^2 omega (a slip angle proportional to the
  // lateral acceleration; AxleSlip), k identified per section from the per-epoch solution (least
  // squares of the lateral velocity on u^2 omega over the run so far, 0.5 s differences) with a
  // zero-mean prior of this sigma. 0: pure rolling (k = 0). An ADT's front axle slides out in a
  // turn (the emulated truck: k ~ -0.035 s^2/m, 3 cm/s at 2.8 m/s on a 20 m radius).
  double axle_slip_gain_sigma_s2pm = 0.1;
  // Crab: each section's non-holonomic factor allows the lateral axle velocity the slip model
  // leaves in the per-epoch solution: its median over this window (s; the fixed lag the last
  // window, the batch the window centred on each epoch; AxleCrab), from samples where the
  // epoch's baselines held the section's pair, its sigma widened by that median's error once per
  // sample of the window (the error is common to them). A truck on a crossfall creeps downhill:
  // the emulated ADT on the haul road's 6 % crossfall by 1-4 cm/s, which the factor, held at
  // zero, turned into 10-20 cm of horizontal antenna error. 0: off.
  double crab_window_sec = 10.0;
  // ... and only where that median exceeds this many sigmas of what the per-epoch track's CLAS
  // errors give over the samples' span (the difference of its mean position error at the two
  // ends, over the span: sigma 4.6 mm/s over 10 s moving): a level site's track shows noise,
  // not a crab.
  double crab_min_sigmas = 3.0;
  // Standstill: where the per-epoch solution's mean antenna position moved horizontally slower
  // than standstill_speed_mps over the last speed_window_sec and over its last half (the batch:
  // at every epoch of the next speed_window_sec too), the transition holds the mean of the four
  // antennas' displacements at zero to standstill_sigma_mps * dt (TransitionSigmas). Standing
  // (static seed 1, proposed) the per-epoch displacement over 0.5 s is 6.4 mm RMS, 18 mm at most,
  // against the threshold's 25 mm; a start from rest at 1 m/s^2 crosses it after 0.22 s
  // (a t^2 / 2 over 0.5 s). A truck at rest does not move. 0: off.
  double standstill_speed_mps = 0.05;
  double standstill_sigma_mps = 0.002;
  // A level site (a test yard, a loading area): while driving, the mean antenna height is held
  // as a standing truck's position is, to this sigma (m/s) times each transition's dt. The
  // emulated truck on the flat figure-8: the mean of its antenna heights moves at 0.3 mm/s RMS
  // (1 mm/s at most; body roll and pitch). 0: off (a site with grades; the default).
  double level_ground_sigma_mps = 0.0;
  // Control point while the truck stands (the standstill verdict above: the fixed lag's causal,
  // the batch's centred), with control_point_model yaw: each section's pitch along its pair from
  // the smoothed antenna heights (the yaw_pitch formula and its covariance), in place of the level
  // sections the yaw formula takes; the body-roll correction is not applied then (no lateral
  // acceleration). A standing truck's pitch is that of the ground under it (the emulated one
  // stands pitched 0.52 deg on both sections), and its antennas, 2.3-2.5 m up, carry the yaw
  // formula's control point 2.2 cm along the heading per 0.52 deg. The smoother ties a standing
  // truck's epochs together (the held mean displacement, the motion prior at rest), so its pair
  // heights there average many epochs' baselines; one moving epoch's pitch carries its baselines'
  // vertical noise, and a moving truck's pitch changes, so moving epochs keep the yaw formula.
  bool standing_pitch = true;
  // Body roll in turns: each section rolls by k a (a its lateral acceleration u omega, as a linear
  // suspension gives), and the yaw model's control point, which takes the sections level, is
  // corrected by that roll (ControlPointRollCorrection). k is identified per section from the
  // attitude form's rolls (core/truck_state.h; the joint shows them where the truck articulates),
  // weighted by their observability squared, by least squares on a over the run so far, with a
  // zero-mean prior of this sigma (rad per m/s^2; 0: off, the paper's level sections). The
  // emulated truck: front 0.0611, rear 0.0016 rad per m/s^2 (truth, figure-8), residual 0.139 deg.
  // The rolls the model leaves enter the control point's covariance with body_roll_residual_sigma_rad
  // in place of the tilt sigmas' roll. Only with control_point_model yaw. First order, and for
  // pairs level in their section: a pair with a lateral or height difference turns its azimuth
  // when rolled, which the yaw formula reads as heading and the correction does not undo.
  double body_roll_gain_sigma_radpmps2 = 0.1;
  double body_roll_residual_sigma_rad = 0.003;
  // A self-check of the identification: a section's gain is applied only while its samples'
  // weighted mean-square residual about k a is at most this times their noise model's (5 mm of
  // joint mismatch over the observability); 1: no more than that noise. A real roll leaves noise
  // (emulated figure-8 0.4-0.8, real RTKLIB on open sky 0.66-0.90); rolls that baseline multipath
  // makes, following the truck's orientation, leave more (real RTKLIB in the degraded pit:
  // 1.1-11, with gains up to twice the truth's).
  double body_roll_max_residual_ratio = 1.0;
  double front_axle_from_joint_m = 3.4;  // the truck's l_f (sim/truck GeometryOptions default)
  double rear_axle_from_joint_m = 3.45;  // the truck's l_r
  // CLAS bias processes (the emulator's calibration, see above).
  double clas_correlated_sigma_h_m = kDefaultScenarioClasHorizontal.correlated_sigma_m;
  double clas_correlated_sigma_v_m = kDefaultScenarioClasVertical.correlated_sigma_m;
  double clas_white_sigma_h_m = kDefaultScenarioClasHorizontal.white_sigma_m;
  double clas_white_sigma_v_m = kDefaultScenarioClasVertical.white_sigma_m;
  double clas_moving_common_factor_h = kDefaultScenarioClasHorizontal.moving_common_factor;
  double clas_moving_common_factor_v = kDefaultScenarioClasVertical.moving_common_factor;
  double clas_moving_independent_factor_h = kDefaultScenarioClasHorizontal.moving_independent_factor;
  double clas_moving_independent_factor_v = kDefaultScenarioClasVertical.moving_independent_factor;
  double clas_moving_speed_mps = 1.0;
  double clas_common_tau_h_sec = 30.0;
  double clas_common_tau_v_sec = 30.0;
  double clas_antenna_tau_sec = 30.0;
  // Moving-base errors correlated in time: the per-antenna carrier multipath is a Gauss-Markov
  // process of this correlation time, carrying this share of a fixed baseline's variance (the
  // rest white: per pair, and the carrier noise). The smoothers keep one baseline factor per
  // epoch as if independent, so the angle variance they report is that of an average of white
  // samples; the reported variance is inflated by what the correlation adds to such an average
  // (CorrelatedAverageInflation). Defaults: the emulator's gnss.moving_base calibration,
  // fixed_tau_sec 5 s and (1 - white_variance_fraction 0.2) (1 - pair_sigma^2 / fixed_sigma_h^2)
  // = 0.8 (1 - 1.5^2 / 2.51^2) = 0.514. 0: the baselines' errors are white (no inflation).
  double moving_base_tau_sec = 5.0;
  double moving_base_correlated_fraction = 0.514;
  // Speed used for the moving fractions: the per-epoch solution's mean antenna position over
  // this span (causal, so batch and fixed-lag see the same weights).
  double speed_window_sec = 1.0;
  // Fixed-lag smoother.
  double window_sec = 2.0;
  int fixed_lag_iterations = 1;  // Gauss-Newton iterations per new epoch (warm started; nearly linear)
  // Batch: Gauss-Newton iterations and convergence on the largest update.
  int max_iterations = 20;
  // Batch with truck motion: the transitions' headings and yaw rates are taken from the guesses
  // (per-epoch positions), then rebuilt from the solution and solved again this many times.
  int motion_relinearisations = 1;
  double step_tolerance_m = 1e-6;  // 1 um: far below the mm-level outputs

  template <class V>
  void VisitFields(V& v) {
    v("accel_psd_h_m2ps3", accel_psd_h_m2ps3,
      Field("m^2/s^3", "motion prior: white-acceleration PSD per horizontal axis of each antenna").Positive());
    v("accel_psd_v_m2ps3", accel_psd_v_m2ps3, Field("m^2/s^3", "motion prior: vertical PSD").Positive());
    v("initial_velocity_sigma_mps", initial_velocity_sigma_mps,
      Field("m/s", "weak prior on the first epoch's antenna velocities").Positive());
    v("accel_psd_along_m2ps3", accel_psd_along_m2ps3,
      Field("m^2/s^3", "truck motion: acceleration PSD along each section's heading (velocities turn with the yaw "
                       "rate; accel_psd_h_m2ps3 is then across it); 0 = isotropic constant velocity")
          .NonNegative());
    v("acceleration_persistence_sec", acceleration_persistence_sec,
      Field("s", "truck motion: the along-heading PSD grows by a^2 times this, a the measured acceleration "
                 "(0 = fixed accel_psd_along_m2ps3)")
          .NonNegative());
    v("axle_slip_gain_sigma_s2pm", axle_slip_gain_sigma_s2pm,
      Field("s^2/m", "motion: prior sigma of each section's identified tyre-slip gain (lateral axle velocity = "
                     "gain * speed^2 * yaw rate; 0 = pure rolling)")
          .NonNegative());
    v("crab_window_sec", crab_window_sec,
      Field("s", "motion: window of the per-epoch solution's lateral axle velocity beyond the slip model that the "
                 "non-holonomic factor allows (a crossfall's crab; 0 = none)")
          .NonNegative());
    v("crab_min_sigmas", crab_min_sigmas,
      Field("-", "motion: a crab is allowed only where it exceeds this many sigmas of the per-epoch track's CLAS noise "
                 "over the window")
          .NonNegative());
    v("nonholonomic_sigma_mps", nonholonomic_sigma_mps,
      Field("m/s", "motion: lateral velocity sigma of each section's axle point (0 = no non-holonomic factor)")
          .NonNegative());
    v("standstill_speed_mps", standstill_speed_mps,
      Field("m/s", "motion: below this speed of the per-epoch solution the truck is standing (0 = no standstill factor)")
          .NonNegative());
    v("standstill_sigma_mps", standstill_sigma_mps,
      Field("m/s", "motion: standing, the mean antenna displacement of a transition is zero to this times its dt")
          .Positive());
    v("level_ground_sigma_mps", level_ground_sigma_mps,
      Field("m/s", "motion: a level site: the mean antenna height of a transition changes by at most this times its "
                   "dt (0 = off, for sites with grades)")
          .NonNegative());
    v("standing_pitch", standing_pitch,
      Field("", "control point (control_point_model yaw): while standing, each section's pitch from its smoothed pair "
                "heights (the yaw_pitch formula)"));
    v("body_roll_gain_sigma_radpmps2", body_roll_gain_sigma_radpmps2,
      Field("rad/(m/s^2)", "control point: prior sigma of each section's identified roll per lateral acceleration "
                           "(0 = off: level sections, the paper's formula)")
          .NonNegative());
    v("body_roll_residual_sigma_rad", body_roll_residual_sigma_rad,
      Field("rad", "control point: sigma of the roll the body-roll model leaves (emulated truck 0.0024)").Positive());
    v("body_roll_max_residual_ratio", body_roll_max_residual_ratio,
      Field("-", "control point: a roll gain is applied only while its samples' mean-square residual is at most this "
                 "times their noise model's")
          .Positive());
    v("front_axle_from_joint_m", front_axle_from_joint_m,
      Field("m", "motion: front axle ahead of the articulation joint (the truck's l_f)").Positive());
    v("rear_axle_from_joint_m", rear_axle_from_joint_m,
      Field("m", "motion: rear bogie centre behind the articulation joint (the truck's l_r)").Positive());
    v("clas_correlated_sigma_h_m", clas_correlated_sigma_h_m,
      Field("m", "CLAS correlated sigma per horizontal axis (default scenarios 0.024)").Positive());
    v("clas_correlated_sigma_v_m", clas_correlated_sigma_v_m,
      Field("m", "CLAS correlated sigma vertical (default scenarios 0.033)").Positive());
    v("clas_white_sigma_h_m", clas_white_sigma_h_m, Field("m", "CLAS white noise per horizontal axis (emulator 0.002)").Positive());
    v("clas_white_sigma_v_m", clas_white_sigma_v_m, Field("m", "CLAS white noise vertical (emulator 0.004)").Positive());
    v("clas_moving_common_factor_h", clas_moving_common_factor_h,
      Field("-", "common CLAS error growth when moving, horizontal (default scenarios 1.0)").Positive());
    v("clas_moving_common_factor_v", clas_moving_common_factor_v,
      Field("-", "common CLAS error growth when moving, vertical (default scenarios 0.83)").Positive());
    v("clas_moving_independent_factor_h", clas_moving_independent_factor_h,
      Field("-", "per-antenna CLAS error growth when moving, horizontal (default scenarios 8.6)").Positive());
    v("clas_moving_independent_factor_v", clas_moving_independent_factor_v,
      Field("-", "per-antenna CLAS error growth when moving, vertical (default scenarios 1.0)").Positive());
    v("clas_moving_speed_mps", clas_moving_speed_mps, Field("m/s", "speed of the full moving growth (emulator 1)").Positive());
    v("clas_common_tau_h_sec", clas_common_tau_h_sec, Field("s", "common bias correlation time, horizontal (default scenarios 30)").Positive());
    v("clas_common_tau_v_sec", clas_common_tau_v_sec, Field("s", "common bias correlation time, vertical (default scenarios 30)").Positive());
    v("clas_antenna_tau_sec", clas_antenna_tau_sec, Field("s", "per-antenna bias correlation time (emulator 30)").Positive());
    v("moving_base_tau_sec", moving_base_tau_sec,
      Field("s", "correlation time of the moving-base baseline errors (emulator fixed_tau_sec 5)").Positive());
    v("moving_base_correlated_fraction", moving_base_correlated_fraction,
      Field("-", "share of a fixed baseline's variance correlated in time (emulator 0.514; 0 = white, no "
                 "inflation of the reported angle variances)")
          .Fraction());
    v("speed_window_sec", speed_window_sec, Field("s", "span of the speed that selects the moving fractions").Positive());
    v("window_sec", window_sec, Field("s", "fixed-lag smoother: window length (older states are marginalised)").Positive());
    v("fixed_lag_iterations", fixed_lag_iterations, Field("-", "fixed-lag: Gauss-Newton iterations per epoch").Min(1));
    v("max_iterations", max_iterations, Field("-", "batch: Gauss-Newton iteration limit").Min(1));
    v("motion_relinearisations", motion_relinearisations,
      Field("-", "batch: solves again after rebuilding the truck-motion transitions from the solution").Min(0));
    v("step_tolerance_m", step_tolerance_m, Field("m", "batch: convergence on the largest update").Positive());
  }
  bool IsValid(std::string* why) const;
};

// Fractions of a fixed CLAS solution's variance per axis (E, N, U) at a speed (m/s): common
// bias, per-antenna bias, white. Each column sums to 1.
struct ClasFractions {
  Eigen::Vector3d common = Eigen::Vector3d::Zero();
  Eigen::Vector3d antenna = Eigen::Vector3d::Zero();
  Eigen::Vector3d white = Eigen::Vector3d::Ones();
};
// shared_of_correlated: the common part of the correlated CLAS variance (the scenarios'
// shared_fraction, 0.977), from ClasSharedOfCorrelated. The split is SplitClasVariance's.
ClasFractions ClasErrorFractions(const SmootherOptions& options, double shared_of_correlated, double speed_mps);

// The one definition of the CLAS common share is EstimatorOptions::clas_shared_fraction: the
// common part of a fixed solution's total variance at standstill. The bias states need the
// common part of the correlated (non-white) variance: s (1 + (white / correlated)^2), per axis
// sigmas of the smoother's calibration (SharedFractionOfCorrelated; horizontal: 0.970 -> 0.977),
// at most 1 - 1e-6 (a per-antenna bias always remains).
double ClasSharedOfCorrelated(double shared_of_total, double correlated_sigma_m, double white_sigma_m);

}  // namespace adt::est
