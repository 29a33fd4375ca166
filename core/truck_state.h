// The truck's output quantities, defined once: front-frame heading, rear-frame heading,
// articulation and control point, computed from the four antenna phase-centre positions through
// the layout's lever arms. Truth (from the true antenna positions), the estimator (from the
// solved ones, with the Jacobian to propagate the covariance), metrics, figures and the docs
// (scenarios/README.md, "Output quantities") all use this one definition.
//
// Definitions (sections F, R; pair 1->2 on F, 3->4 on R; delta = surveyed lever-arm
// difference p_JA(b) - p_JA(a) in the section frame, d = p_WA(b) - p_WA(a) in W):
//   in-section angle   alpha = atan2(delta_y, delta_x)             (0 for a pair along +x)
//   antenna azimuth    theta = atan2(d_N, d_E)                     (the paper's raw theta12, theta34)
//   section heading    psi   = wrap(theta - alpha)                 (yaw of the section's x axis)
//   articulation       gamma = wrap(psi_F - psi_R)                 (joint angle between the x axes)
// psi is the yaw of the section's x axis exactly when the section is level, and for any tilt
// when the pair is at one height in the section (delta_z = 0) up to second order in the tilt;
// a pair whose antennas differ in height by dh errs by about dh * tilt / |delta_xy| (two
// antennas cannot observe the section's roll about their baseline).
//
// Control point (the articulation joint J): the mean over the four antennas of
//   p_WA(i) + R_s * (-p_JA(i)),   R_s = Rz(psi_s)                      (kYaw, the paper)
//                                 R_s = Rz(psi_s) * Rot(n_s, -tau_s)    (kYawTilt)
// with n_s = z x (horizontal direction of delta) and tau_s = elevation(d) - elevation(delta):
// the smallest tilt that carries the surveyed baseline onto the measured one (for a pair
// along x, the section's pitch).
//
// kAttitude: each section's full rotation R_s = Rot(u_s, phi_s) * Rz(psi_s) * Rot(n_s, -tau_s),
// u_s = d_s / |d_s|: two antennas fix all of it but the roll phi_s about their own baseline. The
// joint J is a point of both sections, so the two rolls are found from the condition that both
// sections put J at the same place: J_s(phi_s) = mean over the section's antennas of
// p_WA(i) - R_s p_JA(i), residual r = J_F(phi_F) - J_R(phi_R), minimised (Gauss-Newton) together
// with a weak prior on the rolls (AttitudeOptions: mu = mismatch sigma / roll prior sigma):
//   min |r|^2 + mu^2 (phi_F^2 + phi_R^2).
// dJ_s/dphi_s = -u_s x (R_s m_s) (m_s: mean lever arm of the section) is the direction J can
// slide along for that section alone (the circle about its baseline); the rolls are observable
// when the two directions are not parallel: roll_observability_m_per_rad is the smaller singular
// value of [dJ_F/dphi_F, -dJ_R/dphi_R]. Centreline antennas on a straight truck give parallel
// directions (every antenna on one line through the truck's length): only the combination
// |m_F| phi_F - |m_R| phi_R is seen and the prior holds the rest at the least tilt, so there the
// control point errs by about (joint depth below the baselines) x (the unseen roll). Heading and
// articulation are then the yaws of the sections' x axes R_s e_x, C = (J_F + J_R) / 2.
// Jacobian: forward-mode automatic differentiation of the closed form at the solved rolls, and the
// implicit-function derivative of the rolls (Gauss-Newton: exact where r = 0, i.e. for antenna
// positions of a rigid truck; within |r| / |dr/dphi| of it otherwise).
//
// Usage:
//   TruckStateJacobian jac;
//   const TruckState s = TruckStateFromAntennas(p_WA_W, layout, ControlPointRotation::kYaw, &jac);
//   if (s.front_valid) var_heading = jac.heading * cov12x12 * jac.heading.transpose();
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>

#include "core/antenna_layout.h"
#include "core/types.h"

namespace adt {

// How the lever arms are rotated into W for the control point.
enum class ControlPointRotation {
  kYaw,      // Rz(psi): the paper; exact on level ground, errs by |lever arm| x tilt otherwise
  kYawTilt,  // Rz(psi) and the tilt along each antenna pair (its pitch for a pair along x)
  kAttitude, // full attitude of each section: tilt along the pair and roll about it via the joint
};

// The weak roll prior of kAttitude: the joint-mismatch residual (m) against the roll (rad). The
// ratio mismatch / prior (m/rad) is the roll stiffness of the prior: too large biases a seen roll
// (relative bias (mu / roll_observability)^2), too small lets noise through where the rolls are
// barely seen. Defaults: geometric, 1e-5 m against 0.1 rad (mu = 1e-4 m/rad: a rigid truck's
// antennas give its joint to < 1e-6 m down to an observability of 0.05 m/rad). With noisy
// antennas pass the mismatch's real sigma (about the baselines' sigma, mm): with mu = 0.03 m/rad
// noise gains at most 1 / (2 mu) rad per m where the rolls are barely seen.
// With antenna_covariance_m2 set (the solution's 12x12 covariance of the stacked antennas, as the
// estimator has it), the mismatch is weighted by (J_p S J_p^T + joint_mismatch_sigma_m^2 I)^-1,
// J_p = dr/dp at the least tilt: its noise then sets the balance with the roll prior per epoch
// (the weight is held fixed in the Jacobian's implicit derivative).
struct AttitudeOptions {
  double joint_mismatch_sigma_m = 1e-5;
  double roll_prior_sigma_rad = 0.1;
  const Eigen::Matrix<double, 12, 12>* antenna_covariance_m2 = nullptr;  // not owned; may be null
  // Optional inclinometer on either section: its roll reading atan2(R21, R22) of the section's
  // rotation (rad; NaN = none) with this sigma. Where the joint cannot see the rolls (centreline
  // antennas on a straight truck: a crossfall's roll) it is what makes them observable.
  double inclinometer_roll_front_rad = std::numeric_limits<double>::quiet_NaN();
  double inclinometer_roll_rear_rad = std::numeric_limits<double>::quiet_NaN();
  double inclinometer_sigma_rad = 1e-3;
};

// Below this horizontal separation (m) of a section's two antenna positions its heading is not
// defined (the layout itself must separate them by far more: AntennaLayout::IsValid).
inline constexpr double kMinHorizontalPairSeparationM = 1e-3;

struct TruckState {
  bool front_valid = false;          // heading_rad defined (pair 1-2 horizontally separated)
  bool rear_valid = false;           // heading_rear_rad defined (pair 3-4)
  double heading_rad = 0.0;          // yaw of the front section's x axis, CCW from east, (-pi, pi]
  double heading_rear_rad = 0.0;     // yaw of the rear section's x axis
  double articulation_rad = 0.0;     // heading_rad - heading_rear_rad wrapped, + = front turned left
  Eigen::Vector3d p_WC_W = Eigen::Vector3d::Zero();  // control point, same frame as the input
  // The paper's raw antenna angles (not the truck's unless the pairs lie along the x axes).
  double antenna_azimuth_12_rad = 0.0;    // theta12 = atan2(dN, dE) of antenna 1 -> 2
  double antenna_azimuth_34_rad = 0.0;    // theta34
  double antenna_azimuth_diff_rad = 0.0;  // theta12 - theta34 wrapped
  // kAttitude only (identity / 0 otherwise): the sections' rotations (x fwd, y left, z up in W),
  // how well the joint sees the rolls (m of joint mismatch per rad, 0 = unseen) and the mismatch
  // |J_F - J_R| left at the solution (0 for a rigid truck's antennas).
  Eigen::Matrix3d R_WF = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_WR = Eigen::Matrix3d::Identity();
  double roll_observability_m_per_rad = 0.0;
  double joint_mismatch_m = 0.0;
};

// Derivatives with respect to the stacked antenna positions (p_A1, p_A2, p_A3, p_A4), 12 entries.
struct TruckStateJacobian {
  Eigen::Matrix<double, 1, 12> heading = Eigen::Matrix<double, 1, 12>::Zero();
  Eigen::Matrix<double, 1, 12> heading_rear = Eigen::Matrix<double, 1, 12>::Zero();
  Eigen::Matrix<double, 1, 12> articulation = Eigen::Matrix<double, 1, 12>::Zero();
  Eigen::Matrix<double, 3, 12> control_point = Eigen::Matrix<double, 3, 12>::Zero();
};

// The output quantities from four antenna positions p_A (any frame with W's axes: z up; the
// control point comes out in the same frame). A quantity whose section is not valid is NaN, and
// so is its Jacobian row; the control point needs both sections. `jac` may be null.
TruckState TruckStateFromAntennas(const std::array<Eigen::Vector3d, kNumAntennas>& p_A,
                                  const AntennaLayout& layout, ControlPointRotation rotation,
                                  TruckStateJacobian* jac = nullptr, const AttitudeOptions& attitude = {});

// In-section angle alpha of a section's pair (0: front 1->2, 1: rear 3->4), rad.
double InSectionAngle(const AntennaLayout& layout, int section);

// What SectionJoint needs of the layout for one section (0 front, 1 rear): the mean lever arm
// antenna -> joint in the section frame and the in-section angle of its pair. Fixed by the
// layout, so a factor computes it once.
struct SectionLever {
  Eigen::Vector3d m_m = Eigen::Vector3d::Zero();
  double alpha_rad = 0.0;
};
SectionLever SectionLeverOf(const AntennaLayout& layout, int section);

// The joint J as one section's two antennas put it under kYaw (the section level, its yaw from
// the pair): J_s = mean over the section's antennas of p_WA(i) + Rz(psi_s) (-p_JA(i)); the
// control point of kYaw is (J_F + J_R) / 2. Both sections put the joint at one place on a rigid
// truck up to the tilts kYaw ignores, which is what the estimator's hinge factor uses.
// `jac` (may be null) receives dJ/dp_a and dJ/dp_b, a and b the section's antennas (2s, 2s+1).
// p_a and p_b must be horizontally separated (kMinHorizontalPairSeparationM); else NaN.
Eigen::Vector3d SectionJoint(const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b, const SectionLever& lever,
                             Eigen::Matrix<double, 3, 6>* jac = nullptr);
inline Eigen::Vector3d SectionJoint(const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b,
                                    const AntennaLayout& layout, int section,
                                    Eigen::Matrix<double, 3, 6>* jac = nullptr) {
  return SectionJoint(p_a, p_b, SectionLeverOf(layout, section), jac);
}

}  // namespace adt
