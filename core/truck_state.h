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
// Usage:
//   TruckStateJacobian jac;
//   const TruckState s = TruckStateFromAntennas(p_WA_W, layout, ControlPointRotation::kYaw, &jac);
//   if (s.front_valid) var_heading = jac.heading * cov12x12 * jac.heading.transpose();
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/antenna_layout.h"
#include "core/types.h"

namespace adt {

// How the lever arms are rotated into W for the control point.
enum class ControlPointRotation {
  kYaw,      // Rz(psi): the paper; exact on level ground, errs by |lever arm| x tilt otherwise
  kYawTilt,  // Rz(psi) and the tilt along each antenna pair (its pitch for a pair along x)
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
                                  TruckStateJacobian* jac = nullptr);

// In-section angle alpha of a section's pair (0: front 1->2, 1: rear 3->4), rad.
double InSectionAngle(const AntennaLayout& layout, int section);

}  // namespace adt
