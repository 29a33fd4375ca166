// The smoothers' state over time and the factors that only they add. The measurement factors
// (CLAS, moving base, baseline length) are the per-epoch estimator's, through EpochFactorCost:
// nothing here writes those residuals again.
//
// State of one epoch (kStateDim = 39, all in W, relative to the smoother's origin):
//   [ 0,12)  x_i   antenna positions 1..4 (m)
//   [12,24)  v_i   antenna velocities (m/s)
//   [24,27)  b_c   common CLAS bias (m)
//   [27,39)  b_i   per-antenna CLAS biases (m)
// Why antenna positions and not a truck state (control point, heading, articulation, rates):
// the per-epoch factors are defined on antenna positions, so they enter unchanged, and the output
// quantities come from the one definition in core/truck_state.h like every other method's; the
// articulated geometry enters through the moving-base baselines and the rigid lengths of every
// epoch (mm level), which tie the four antennas much tighter than any kinematic prior would.
//
// Factors (each a ceres::CostFunction on one 39-block per epoch; whitened residuals):
//   EpochFactorCost   a per-epoch Factor (factors.h); a CLAS factor reads x_i + b_c + b_i
//   TransitionCost    epochs k, k+1: per antenna constant velocity with white acceleration
//                     (6 rows; with truck motion the velocity turns at the section's yaw rate
//                     and the acceleration is small along the heading), common and per-antenna Gauss-Markov bias between-factors
//                     r = (b' - phi b) / (sigma sqrt(1 - phi^2)), phi = exp(-dt / tau) (15 rows); a
//                     standing truck (or a level site, vertically): the mean antenna displacement
//                     is zero (3 rows, zero where not held)
//   StatePriorCost    first epoch: biases at their stationary sigma, weak velocity prior
//   NonholonomicCost  one section (antennas 1-2 or 3-4): the velocity of its axle point (front
//                     axle, rear bogie centre) has no lateral component beyond the tyres' slip
//                     (AxleSlip), from the two antennas' positions and velocities. With
//                     both sections the speed follows from heading rate and articulation (the
//                     articulated kinematics), which bridges a CLAS outage while the baselines
//                     hold the geometry.
//
// Usage:
//   auto c = std::make_shared<EpochFactorCost>(factor, /*with_bias=*/true);
//   TransitionSigmas s = ...;  auto t = std::make_shared<TransitionCost>(dt, s);
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "core/antenna_layout.h"
#include "core/types.h"
#include "estimator/factors.h"

namespace adt::est {

inline constexpr int kStateDim = 39;
inline constexpr int kPosOffset = 0;
inline constexpr int kVelOffset = 12;
inline constexpr int kCommonBiasOffset = 24;
inline constexpr int kAntennaBiasOffset = 27;
using SmootherState = Eigen::Matrix<double, kStateDim, 1>;
using SmootherMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;

// phi = exp(-dt / tau) and the between-factor sigma sqrt(1 - phi^2) * sigma of a first-order
// Gauss-Markov process with stationary sigma `sigma` (exact discretisation).
double GaussMarkovPhi(double dt_sec, double tau_sec);
double GaussMarkovStepSigma(double dt_sec, double tau_sec, double sigma);

// A per-epoch factor on the epoch's 39-block. With `with_bias` (CLAS only) the factor's antenna
// reads x_i + b_c + b_i: the CLAS solution measures the antenna plus both biases.
class EpochFactorCost final : public ceres::SizedCostFunction<ceres::DYNAMIC, kStateDim> {
 public:
  EpochFactorCost(const Factor& factor, bool with_bias);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const Factor& factor() const { return factor_; }
  bool with_bias() const { return with_bias_; }
  // The 3-column groups of the state the Jacobian is non-zero in (offsets into the 39-block).
  int num_groups() const { return num_groups_; }
  int group(int g) const { return groups_[g]; }

 private:
  Factor factor_;
  bool with_bias_;
  int num_groups_ = 0;
  std::array<int, kMaxFactorVariables + 2> groups_{};  // its antennas, then (with_bias) the two biases
};

// Per-axis process sigmas of one transition (E, N, U).
struct TransitionSigmas {
  Eigen::Vector3d accel_psd = Eigen::Vector3d::Constant(0.1);  // m^2/s^3, per W axis (isotropic model)
  // Truck motion (set by the smoother per transition, at the state it starts from): antenna i's
  // velocity turns with its section's yaw rate (a rigid section in a steady turn: every point's
  // velocity rotates at the yaw rate), and its white acceleration has PSD accel_psd_W[i] (3x3, W:
  // small along the section's heading, the speed being nearly constant; large across it).
  bool truck_motion = false;
  std::array<Eigen::Matrix3d, kNumAntennas> accel_psd_W{};
  std::array<double, kNumAntennas> yaw_rate_radps{};
  Eigen::Vector3d common_sigma = Eigen::Vector3d::Constant(0.02);  // stationary, m
  Eigen::Vector3d common_tau = Eigen::Vector3d::Constant(120.0);   // s
  std::array<Eigen::Vector3d, kNumAntennas> antenna_sigma{
      Eigen::Vector3d::Constant(0.003), Eigen::Vector3d::Constant(0.003), Eigen::Vector3d::Constant(0.003),
      Eigen::Vector3d::Constant(0.003)};
  double antenna_tau = 30.0;
  // Per W axis, > 0: the mean of the four antennas' displacements over the transition is zero to
  // this sigma times dt (a standing truck: every axis; a level site: the height). The mean
  // only: the translation stays put, so the slowly varying common CLAS bias averages out (a
  // position can no longer follow it), while each antenna's own motion noise leaves the
  // rotation to the motion prior, so the moving-base errors (correlated in time, independent in
  // the factors) are not averaged more than while driving. Constant velocity alone cannot hold
  // a position: its white acceleration lets it walk by sqrt(q dt^3 / 12) per step even at zero
  // velocity.
  Eigen::Vector3d mean_displacement_sigma_mps = Eigen::Vector3d::Zero();
};

inline constexpr int kTransitionDim = 6 * kNumAntennas + 3 + 3 * kNumAntennas + 3;  // 42

class TransitionCost final : public ceres::SizedCostFunction<kTransitionDim, kStateDim, kStateDim> {
 public:
  TransitionCost(double dt_sec, const TransitionSigmas& sigmas);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // The factor's contribution to the normal equations, exploiting its structure (it is linear):
  // h00 += J0^T J0, h01 += J0^T J1, h11 += J1^T J1, g0 += J0^T r, g1 += J1^T r (any of them may
  // be null). Returns 0.5 |r|^2.
  double AddNormal(const SmootherState& s0, const SmootherState& s1, SmootherMatrix* h00, SmootherMatrix* h01,
                   SmootherMatrix* h11, SmootherState* g0, SmootherState* g1) const;
  // The coupling block J0^T J1 (constant: the factor is linear) as its non-zero entries.
  struct Entry {
    int row, col;
    double value;
  };
  const std::vector<Entry>& coupling() const { return coupling_; }

 private:
  std::vector<Entry> coupling_;
  double dt_;
  // Per antenna: e = [p1 - p0 - v0 dt; v1 - Rz(yaw_rate dt) v0] = s1 - M0 s0 on (p, v), and the
  // 6x6 square-root information of its process noise.
  std::array<Eigen::Matrix<double, 6, 6>, kNumAntennas> m0_;
  std::array<Eigen::Matrix<double, 6, 6>, kNumAntennas> motion_sqrt_info_;
  // The factor is linear: its information W = L^T L, M0^T W and M0^T W M0 are constants
  // (AddNormal runs for every epoch of every iteration).
  std::array<Eigen::Matrix<double, 6, 6>, kNumAntennas> info_, m0_info_, m0_info_m0_;
  Eigen::Vector3d common_phi_, common_inv_sigma_;
  std::array<Eigen::Vector3d, kNumAntennas> antenna_inv_sigma_;
  double antenna_phi_;
  Eigen::Vector3d hold_weight_ = Eigen::Vector3d::Zero();  // per axis 1 / (4 sigma dt); 0: not held
};

inline constexpr int kStatePriorDim = 12 + 15;
class StatePriorCost final : public ceres::SizedCostFunction<kStatePriorDim, kStateDim> {
 public:
  StatePriorCost(double velocity_sigma_mps, const TransitionSigmas& sigmas);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double inv_velocity_sigma_;
  Eigen::Matrix<double, 15, 1> inv_bias_sigma_;
};

// The slip gain of one section's axle, k (s^2/m): its lateral velocity is k u^2 omega (u the axle
// point's longitudinal speed, omega the section's yaw rate), i.e. a slip angle proportional to
// the lateral acceleration u omega, as a tyre of linear cornering stiffness gives; 0 is pure
// rolling. Shared between the factors of one section and the smoother that identifies it.
struct AxleSlip {
  double gain_s2pm = 0.0;
};

// A section's crab at one epoch, from a window of the per-epoch solution: the lateral velocity of
// its axle point beyond the slip model, held as a lateral velocity and a slip regressor u^2 omega
// such that the factor allows lateral_mps - k regressor_m2ps3 (with the smoother's gain k at the
// time that is the window's figure; a later k moves it as the window's mean regressor says). A
// truck on a crossfall creeps downhill: the tyres hold the slope's lateral force by the slip angle
// a turn's would take. Set by the smoother (the batch after the last epoch), read at each
// evaluation.
struct AxleCrab {
  double lateral_mps = 0.0;
  double regressor_m2ps3 = 0.0;
  // The factor's sigma over its own: the crab's error, common to the window's samples, counts
  // once per sample (1: no crab).
  double sigma_scale = 1.0;
};
// The crab those give with slip gain k_s2pm (m/s).
inline double CrabOf(const AxleCrab& c, double k_s2pm) { return c.lateral_mps - k_s2pm * c.regressor_m2ps3; }

// The axle point's velocity of one section (horizontal) from its two antennas' positions and
// velocities, in the section frame: longitudinal (forward) and lateral (left), and the pair's
// yaw rate cross(d, v_b - v_a) / |d|^2. The section's heading is the azimuth of its antenna pair
// minus that pair's azimuth in the section frame (the layout); the axle point is p_JP_S
// (section frame, relative to the joint) and its velocity v_a + omega x (P - x_a).
class AxleKinematics {
 public:
  // rear: the section of antennas 3, 4 (else 1, 2).
  AxleKinematics(const adt::AntennaLayout& layout, bool rear, const Eigen::Vector2d& p_JP_S);
  template <class T>
  void Evaluate(const T* xa, const T* xb, const T* va, const T* vb, T* longitudinal, T* lateral, T* yaw_rate) const {
    using std::atan2, std::cos, std::sin;
    const T dx = xb[0] - xa[0], dy = xb[1] - xa[1];
    const T psi = atan2(dy, dx) - T(pair_azimuth_S_rad_);
    const T c = cos(psi), s = sin(psi);
    const T omega = (dx * (vb[1] - va[1]) - dy * (vb[0] - va[0])) / (dx * dx + dy * dy);
    const T rx = c * r_aP_S_.x() - s * r_aP_S_.y(), ry = s * r_aP_S_.x() + c * r_aP_S_.y();
    const T vpx = va[0] - omega * ry, vpy = va[1] + omega * rx;
    *longitudinal = c * vpx + s * vpy;
    *lateral = -s * vpx + c * vpy;
    *yaw_rate = omega;
  }
  int antenna_a() const { return a_; }  // 0-based; the other is antenna_a() + 1

 private:
  int a_ = 0;
  Eigen::Vector2d r_aP_S_;      // axle point relative to antenna a, section frame
  double pair_azimuth_S_rad_;   // azimuth of antenna b - a in the section frame
};

// Lateral velocity of a section's axle point less its slip k u^2 omega (AxleSlip, read at each
// evaluation and held constant in the Jacobian) and less its crab (AxleCrab, when given),
// whitened by sigma_mps (1 residual). Horizontal: heights and vertical velocities do not enter.
class NonholonomicCost final : public ceres::SizedCostFunction<1, kStateDim> {
 public:
  // rear: the section of antennas 3, 4 (else 1, 2). slip: null = pure rolling; crab: null = none.
  NonholonomicCost(const adt::AntennaLayout& layout, bool rear, const Eigen::Vector2d& p_JP_S, double sigma_mps,
                   std::shared_ptr<const AxleSlip> slip = nullptr, std::shared_ptr<const AxleCrab> crab = nullptr);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  int num_groups() const { return 4; }
  int group(int g) const { return groups_[g]; }
  const AxleKinematics& kinematics() const { return kinematics_; }

 private:
  template <class T>
  T Residual(const T* xa, const T* xb, const T* va, const T* vb) const;

  AxleKinematics kinematics_;
  std::shared_ptr<const AxleSlip> slip_;
  std::shared_ptr<const AxleCrab> crab_;
  std::array<int, 4> groups_{};
  double inv_sigma_;
};

}  // namespace adt::est
