// The smoothers: the per-epoch factors of a method (CLAS, moving base, baseline length, built by
// EpochEstimator::BuildProblem, so validation and weights are the per-epoch method's) over many
// epochs, tied by a constant-velocity motion prior per antenna and by CLAS bias states (common
// 3-D + per antenna, first-order Gauss-Markov; smoother_factors.h). Without the bias states a
// smoother would shrink the reported variance by the number of epochs while the slowly varying
// CLAS error stays; with them the output covariance keeps it (honest NEES).
//
//   smoother_batch       every epoch in one problem (block-tridiagonal Gauss-Newton,
//                        smoother_chain.h), marginal covariances of every epoch; post-processing.
//   smoother_fixed_lag   a window of SmootherOptions::window_sec; older states are marginalised
//                        into a Gaussian prior (Schur complement); output at the newest epoch.
//
// A method is a smoother by its name: "smoother_batch..." or "smoother_fixed_lag..." (prefix, so
// variants can be named, e.g. smoother_batch_no_huber). Its MethodOptions choose the factors and
// kernels as for a per-epoch method (defences other than the kernels are not applied).
//
// Usage:
//   Smoother s(SmootherKind::kFixedLag, SmootherFixedLagMethod(), options, smoother_options, layout);
//   for (const GnssEpoch& e : epochs) use(s.Push(e));          // fixed lag: newest epoch
//   Smoother b(SmootherKind::kBatch, SmootherBatchMethod(), ...);
//   for (const GnssEpoch& e : epochs) b.Push(e);               // batch: placeholders
//   std::vector<StateEstimate> all = b.Finish();                // batch: one per epoch, in order
#pragma once

#include <array>
#include <deque>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "core/antenna_layout.h"
#include "core/types.h"
#include "estimator/epoch_estimator.h"
#include "estimator/smoother_chain.h"
#include "estimator/smoother_options.h"

namespace adt::est {

enum class SmootherKind { kNone, kBatch, kFixedLag };
SmootherKind SmootherKindOf(std::string_view method_name);

// proposed's factors with Huber on the moving-base blocks too (a wrong fix held for minutes
// is down-weighted inside the window).
MethodOptions SmootherBatchMethod();     // "smoother_batch"
MethodOptions SmootherFixedLagMethod();  // "smoother_fixed_lag"

// The factor by which the smoother scales each moving-base factor's square-root information in
// an epoch problem so that the baselines, which share their antennas' carrier errors, do not
// count their antennas' information more than once: 1 / sqrt(a / f + 1 - a), f = (V - 1) / E
// for E baselines over V antennas (1 for a spanning tree, 1/2 for the six of four antennas),
// a = EstimatorOptions::moving_base_antenna_fraction.
double MovingBaseInformationScale(const EpochProblem& problem, double antenna_fraction);

// The variance of an average of samples whose errors are correlated in time, over the variance
// the same average has if they were white: (1 - c) + c (1 + a phi) / (1 - a phi), for a share c
// of each sample's variance that is first-order Gauss-Markov with correlation phi between
// consecutive samples (the rest white), averaged by an exponential filter of weights
// (1 - a) a^l, a = (n - 1) / (n + 1), whose white-noise variance is 1 / n of a sample's
// (n >= 1 samples' worth). A two-sided exponential of the same n gives within 2 % of it up to
// n = 18 and 7 % at n = 78 (phi 0.99, computed), so it serves the batch too.
double CorrelatedAverageInflation(double n_eff, double phi, double correlated_fraction);

struct SmootherReport {
  int epochs = 0;
  int iterations = 0;
  bool converged = false;
  bool failed = false;
  double solve_sec = 0.0;  // CPU
  // The identified tyre-slip gains (AxleSlip) of the front and rear sections at the end.
  std::array<double, 2> slip_gain_s2pm{};
  // The identified body-roll gains (rad per m/s^2 of lateral acceleration), front and rear.
  std::array<double, 2> roll_gain_radpmps2{};
  // Their samples' mean-square residual over the noise model's (NaN before two samples), and
  // whether the gains are applied (that ratio at most body_roll_max_residual_ratio).
  std::array<double, 2> roll_residual_ratio{};
  std::array<bool, 2> roll_applied{};
  // Output epochs whose control point a section's gain corrected (the fixed lag's test is that
  // of the run so far, so it can pass on part of a run only).
  std::array<int, 2> roll_applied_epochs{};
  // The largest crab (lateral axle velocity beyond the slip model, m/s) a section's
  // non-holonomic factors allowed, front and rear (0 with crab_window_sec 0; the fixed lag's
  // as set, the batch's with the final slip gain).
  std::array<double, 2> crab_max_mps{};
  std::array<int, 2> crab_epochs{};  // epochs whose factor allowed a crab, front and rear
  int control_point_epochs = 0;  // output epochs with a control point
  int standing_transitions = 0;  // transitions of a standing truck (their mean displacement held)
  std::string BriefReport() const;
};

class Smoother {
 public:
  Smoother(SmootherKind kind, const MethodOptions& method, const EstimatorOptions& options,
           const SmootherOptions& smoother, const adt::AntennaLayout& layout);

  // Fixed lag: the estimate of this (the newest) epoch. Batch: an estimate with nothing valid;
  // the real ones come from Finish().
  adt::StateEstimate Push(const adt::GnssEpoch& epoch);
  // Batch: every pushed epoch's estimate, in order (empty for fixed lag).
  std::vector<adt::StateEstimate> Finish();
  bool buffers() const { return kind_ == SmootherKind::kBatch; }
  const std::string& name() const { return method_.name; }
  SmootherReport report() const;  // with the slip gains identified so far
  int window_epochs() const { return chain_.size(); }

 private:
  struct EpochRecord {  // what the output of an epoch needs besides the chain's state
    adt::StateEstimate verdicts;  // verdicts/reasons from BuildProblem
    bool any_factor = false;
    double speed_mps = 0.0;  // of the per-epoch solution (the control-point model error's tilts)
    bool standing = false;   // the per-epoch solution stood still up to this epoch (Standing)
    // The per-epoch solution's angle variances at the last epoch (this one or earlier) whose
    // angle its baselines held (NaN before one): how much one epoch of baselines tells.
    double epoch_heading_var_rad2 = std::numeric_limits<double>::quiet_NaN();
    double epoch_articulation_var_rad2 = std::numeric_limits<double>::quiet_NaN();
    bool baselines_tie_all = false;  // the epoch's own baselines tie all four antennas together
  };
  void AddEpoch(const adt::GnssEpoch& epoch);
  // lateral_accel: LateralAccelerations(k) (read only with the body-roll model on).
  // standing: the standstill verdict of epoch k (the fixed lag's causal one, the batch's centred).
  adt::StateEstimate Output(int k, const PositionCovariance& cov, const EpochRecord& record,
                            const std::array<double, 2>& lateral_accel, bool standing) const;
  // Each section's lateral acceleration u omega at chain epoch k: its forward speed from the
  // velocity states, its yaw rate from the heading change over kYawSpanSec around k (positions,
  // which the baselines hold).
  std::array<double, 2> LateralAccelerations(int k) const;
  // One sample of the body-roll identification: the attitude form's rolls at epoch k (smoothed
  // positions, covariance `cov`) against the lateral accelerations, weighted by the observability
  // squared; only where the epoch's own baselines tie the four antennas (the joint's mismatch is
  // then millimetres; float pairs make it centimetres and the rolls follow their errors).
  void LearnRoll(int k, const PositionCovariance& cov, const EpochRecord& record,
                 const std::array<double, 2>& lateral_accel);
  bool RollModelOn() const;
  // The control point of epoch k is the yaw_pitch formula's (smoother_options.h, standing_pitch).
  bool StandingPitchAt(bool standing) const;
  // The body-roll correction (gains that pass their self-check) applies to the control point.
  bool RollCorrectionAt(bool standing) const;
  // Adds an output epoch to the report's control-point and roll-applied counts.
  void CountControlPoint(const adt::StateEstimate& est, bool standing);
  // CorrelatedAverageInflation of a smoothed angle variance against the per-epoch one of the
  // baselines (1 where there is none, or the smoothed variance is not smaller).
  double MovingBaseTimeInflation(int k, double epoch_var, double smoothed_var) const;
  double SpeedAt(double t_sec, const Eigen::Vector3d& mean_W, bool valid);
  // After SpeedAt: the per-epoch solution's mean antenna position moved slower than
  // standstill_speed_mps horizontally over the last speed_window_sec and over its last half.
  bool Standing(double t_sec) const;
  // Per W axis, the sigma of a transition's held mean antenna displacement (0: not held).
  Eigen::Vector3d HeldDisplacementSigmas(bool standing) const;
  // The heading-aligned noise of a transition from `from` (along-heading PSD `along_psd`) and
  // its sections' yaw rates.
  void SetTruckMotion(const SmootherState& from, const std::array<double, 2>& yaw_rate_radps, double along_psd,
                      TransitionSigmas* sigmas) const;
  double SectionHeading(const SmootherState& x, int section) const;
  Eigen::Vector2d AxlePoint(bool rear) const;  // p_JP_S of the section's axle point
  // Front and rear yaw rates from the heading change between chain epochs from and to.
  std::array<double, 2> YawRates(int from, int to) const;
  // Front and rear yaw rates from a state's antenna velocities.
  std::array<double, 2> VelocityYawRates(const SmootherState& x) const;
  // From the per-epoch positions now and `span` earlier (all four antennas): the slip-gain
  // sums of both sections, the acceleration history and, per section where crab_sample, a crab
  // sample (only where the epoch's baselines held the pair over the span: a pair heading from
  // CLAS alone swings the axle point sideways by its lever arm, which the crab's gate, counting
  // position errors only, would take for a creep).
  void LearnMotion(double t_sec, double span_sec, const std::array<Eigen::Vector3d, kNumAntennas>& then_W,
                   const std::array<Eigen::Vector3d, kNumAntennas>& now_W, const std::array<bool, 2>& crab_sample);
  // The along-heading PSD of a transition starting at t_sec: causal for the fixed lag (the
  // largest acceleration centred within the last second), centred for the batch.
  double AlongPsd(double t_sec, bool centred) const;

  SmootherKind kind_;
  MethodOptions method_;
  EstimatorOptions options_;
  SmootherOptions smoother_;
  adt::AntennaLayout layout_;
  EpochEstimator per_epoch_;
  SmootherChain chain_;
  std::deque<EpochRecord> records_;  // parallel to the chain's epochs
  bool have_origin_ = false;
  Eigen::Vector3d origin_W_ = Eigen::Vector3d::Zero();
  double shared_of_correlated_ = 0.98;  // from EstimatorOptions::clas_shared_fraction
  TransitionSigmas sigmas_;          // last process sigmas (held while no fixed CLAS)
  bool sigmas_set_ = false;
  std::deque<std::pair<double, Eigen::Vector3d>> speed_history_;
  std::deque<std::pair<double, std::array<Eigen::Vector3d, kNumAntennas>>> guess_history_;  // batch guesses
  double speed_mps_ = 0.0;
  // The last per-epoch angle variances its baselines held (EpochRecord).
  double epoch_heading_var_ = std::numeric_limits<double>::quiet_NaN();
  double epoch_articulation_var_ = std::numeric_limits<double>::quiet_NaN();
  // Motion learnt from the per-epoch solution: per section the slip-gain least-squares sums
  // (sum x^2, sum x y with x = u^2 omega, y the lateral axle velocity) and the gains the
  // non-holonomic factors read; the speed and |acceleration| histories (centre time, value).
  std::array<std::shared_ptr<AxleSlip>, 2> slip_;
  std::array<std::shared_ptr<const NonholonomicCost>, 2> nonholonomic_;
  std::array<double, 2> slip_xx_{}, slip_xy_{};
  // Crab, per section: the per-epoch solution's axle-point samples (centre time, span, lateral
  // velocity, slip regressor u^2 omega; the fixed lag keeps the last crab window, the batch all),
  // and the batch's crab of every chain epoch (filled in Finish(), centred) with the sigma of a
  // displacement of the track at that epoch (CrabDisplacementSigmaM).
  struct CrabSample {
    double t_sec, span_sec, lateral_mps, regressor_m2ps3;
  };
  std::array<std::deque<CrabSample>, 2> crab_samples_;
  std::array<std::vector<std::shared_ptr<AxleCrab>>, 2> batch_crabs_;
  std::array<std::vector<double>, 2> batch_crab_displacement_sigma_m_;
  // Since when each section's pair has been tied by the epoch's baselines without a break (inf: not now).
  std::array<double, 2> tied_since_sec_ = {std::numeric_limits<double>::infinity(),
                                           std::numeric_limits<double>::infinity()};
  // The median of the samples with centre times in [from, to], or no crab where there are none,
  // they cover less than half their span, or it is within crab_min_sigmas of the track's slow
  // CLAS error over the samples' span (displacement_sigma_m over the span).
  AxleCrab CrabOver(int section, double from_sec, double to_sec, double displacement_sigma_m) const;
  mutable std::vector<double> crab_scratch_;  // CrabOver's samples (kept to spare an allocation per epoch)
  // The sigma (m) of the difference of the section's mean CLAS position error between two times
  // far apart, from the current epoch's bias sigmas.
  double CrabDisplacementSigmaM(int section) const;
  // The crab of a new chain epoch's non-holonomic factor (the batch: a placeholder Finish() fills).
  std::shared_ptr<const AxleCrab> EpochCrab(int section, double t_sec);
  void NoteCrab(int section, const AxleCrab& crab);
  // Body roll, per section: the weighted sums of a^2, a r and r^2, the gain, the self-check's
  // ratio, the sample count and whether the gain passes (is applied to the control point).
  std::array<double, 2> roll_aa_{}, roll_ap_{}, roll_pp_{}, roll_gain_{};
  std::array<double, 2> roll_ratio_ = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::array<int, 2> roll_samples_{};
  std::array<bool, 2> roll_passes_{};
  std::deque<std::pair<double, double>> motion_speed_;
  std::deque<std::pair<double, double>> acceleration_;  // fixed lag: the last seconds; batch: all
  // Batch: the transitions' sigmas and steps, built into factors in Finish() (their along PSD
  // uses the acceleration around them).
  struct PendingTransition {
    double dt_sec = 0.0;
    TransitionSigmas sigmas;
  };
  std::vector<PendingTransition> pending_;
  SmootherReport report_;
};

}  // namespace adt::est
