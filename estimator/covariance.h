// Honest output covariance of the per-epoch estimate. The estimate keeps each method's weights
// (the paper's method stays the paper's); its covariance is that of the estimator under an error
// model of the measurements that knows what the weights ignore:
//  - CLAS (and reference RTK) errors are largely common to all antennas: a shared source whose
//    variance is EstimatorOptions::clas_shared_fraction* of the best antenna's (smallest
//    reported variance), the same on every antenna (AntennaSharedFraction); the common part
//    cancels in heading and articulation, not in the control point;
//  - the six moving-base baselines carry four antennas' carrier errors: baseline (a, b) =
//    e_b - e_a (each antenna half of the pair's variance) plus a per-pair part;
//  - the rigid-length priors are exact (the layout is the truth's): no error, only weight;
//  - the control point's formula ignores part of the sections' attitude: its error from the
//    unmodelled tilt is added to the control point's covariance (ControlPointModelCovariance).
// With the linearised estimator dx = H^-1 sum_f A_f e_f (A_f = rho'_f J_f^T, J_f whitened,
// H = sum rho'_f J_f^T J_f) the covariance is the sandwich H^-1 M H^-1 with
// M = sum_sources v_s v_s^T + sum_f (1 - shared_f) error_scale_f^2 A_f A_f^T,
// v_s = sum_f coef_(f,s) error_scale_f A_f. Sources: kClasCommon, kRtkCommon, kAntenna0 + i.
//
// Usage:
//   StateMatrix cov;
//   if (EstimateCovariance(problem, x, &cov)) use(cov);   // 12x12, m^2
#pragma once

#include "estimator/epoch_problem.h"

namespace adt::est {

inline constexpr int kSourceClasCommon = 0;
inline constexpr int kSourceRtkCommon = 1;
inline constexpr int kSourceAntenna0 = 2;  // + antenna index: its carrier error (moving base)
inline constexpr int kNumErrorSources = kSourceAntenna0 + kNumAntennas;

// Sets f's error model (the fields error_scale, source, source_coef of Factor): a position
// factor with shared fraction `shared` of its variance on `source`; a baseline with antenna
// fraction `antenna_fraction` on its two antennas' sources; a length prior exact.
// error_scale: the whitened error's sd when the factor's weight is not the reported covariance's
// (the fault search weights CLAS by its independent part: 1 / sqrt(1 - shared)).
void SetPositionErrorModel(int source, double shared, Factor* f, double error_scale = 1.0);
void SetBaselineErrorModel(double antenna_fraction, Factor* f);
void SetExactPrior(Factor* f);

// The shared fraction of one antenna's fixed CLAS solution, given the fraction of the best one
// (smallest reported variance): the common error is one vector, so its variance is the same on
// every antenna and its share falls as the antenna's own variance rises (site multipath).
// Variances: the trace of the horizontal block of each reported covariance.
double AntennaSharedFraction(double fraction_of_best, double best_variance_m2, double variance_m2);

// Control-point model error: the part of the sections' attitude that `model` ignores, as a
// covariance of the control point (m^2, W), to be added to the propagated one.
// The control point C is the mean over the four antennas of p_WA(i) - R_s p_JA(i); a section
// whose true rotation is R_s (I + [theta_s]x) (theta_s = roll, pitch, 0 about its own x, y)
// while the model takes R_s gives C - J = sum_s G_s theta_s, G_s = -(1/2) R_s [m_s]x, m_s the
// mean lever arm p_JA of the section's two antennas (first order in the tilt). With the tilts'
// covariance S_s (per section, the sigmas of `sigma_rad`) and the cross-covariance
// rho * diag(s_F s_R) of the same axes of the two sections:
//   Cov = sum_s G_s S_s G_s^T + G_F S_FR G_R^T + G_R S_FR^T G_F^T.
// kYaw ignores roll and pitch (R_s = Rz(heading_s)); kYawPitch estimates the tilt along each
// pair and ignores only the rotation about the pair's own direction u_s (in-section angle alpha:
// S_s = (u^T diag(roll^2, pitch^2, 0) u) u u^T); kAttitude estimates both and gets no term (its
// roll solve's unseen combination, where the joint does not see the rolls, is not modelled).
Eigen::Matrix3d ControlPointModelCovariance(ControlPointModel model, const AntennaLayout& layout,
                                            double heading_front_rad, double heading_rear_rad,
                                            const SectionTiltSigmas& sigma_rad, double correlation);

// The control point of the yaw model (kYaw) corrected for known section rolls (rad, about each
// section's own x axis): by the first-order model above, C - J = -(1/2) sum_s G_s theta_s, so
// rolls phi_s move it by +(1/2) sum_s G_s (phi_s, 0, 0). The returned vector is that move (W).
Eigen::Vector3d ControlPointRollCorrection(const AntennaLayout& layout, double heading_front_rad,
                                          double heading_rear_rad, const std::array<double, 2>& roll_rad);

// Covariance (m^2) of the hinge factor's joint mismatch J_F - J_R (SectionJoint) on a rigid
// truck: what the sections' tilts (TiltSigmasAt, at the measured speed) do to two level
// sections' joints, plus options.hinge_sigma_m^2 per axis.
Eigen::Matrix3d HingeMismatchCovariance(const EstimatorOptions& options, const AntennaLayout& layout,
                                        double heading_front_rad, double heading_rear_rad, double speed_mps);

// The tilt sigmas at a measured speed: standing below, moving at clas_moving_speed_mps and above,
// linear in between; an unknown speed (NaN) takes the larger of the two per entry.
SectionTiltSigmas TiltSigmasAt(const EstimatorOptions& options, double speed_mps);

// The control-point model error a method reports (per-epoch methods and smoothers alike): the
// options' model, tilt sigmas at the measured speed (TiltSigmasAt) and tilt correlation.
Eigen::Matrix3d ControlPointModelCovarianceAt(const EstimatorOptions& options, const AntennaLayout& layout,
                                              double heading_front_rad, double heading_rear_rad, double speed_mps);

// The sandwich covariance of x (relative coordinates; inactive antennas get zero blocks).
// False if the information matrix is singular.
bool EstimateCovariance(const EpochProblem& problem, const StateVector& x, StateMatrix* cov);

}  // namespace adt::est
