// Options of the per-epoch estimator: which factors a method uses, how robust kernels are set,
// which solver minimises the cost, and when a reported covariance counts as bad data.
//
// A method is a named set of factors run on the same epochs as the others. The three named
// defaults follow the paper: ClasOnlyMethod() ("Only CLAS"), ProposedMethod() (CLAS + moving base
// + baseline length) and RtkReferenceMethod() (reference-station RTK + moving base + baseline
// length, the paper's "RTK-GNSS" column).
//
// Usage:
//   adt::est::EstimatorOptions options;              // the three methods, Newton solver
//   options.solver = adt::est::Solver::kCeres;       // or kTinySolver
//   std::string why;
//   if (!options.IsValid(&why)) throw adt::InputError(why);
//
// Robust thresholds are in sigmas of the whitened block (STYLE.md 6): for a 3-D block the norm of
// an inlier residual has median ~1.54 and 95% point ~2.80, so Huber(1.0) would put most inliers
// in the linear region (FACTS.md: Ceres then stalls). The default 2.8 leaves ~95% of inliers
// quadratic.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "core/fields.h"
#include "core/truck_state.h"
#include "estimator/clas_error_model.h"
#include "estimator/smoother_options.h"

namespace adt::est {

// Robust kernel rho(s) of the squared whitened norm s of one block; k = threshold in sigmas.
enum class RobustLoss {
  kNone,           // rho = s
  kHuber,          // s <= k^2: s; else 2 k sqrt(s) - k^2
  kCauchy,         // k^2 log(1 + s / k^2)
  kGemanMcClure,   // k^2 s / (k^2 + s)      (redescending)
  kDcs,            // dynamic covariance scaling: s <= k^2: s; else 3 k^2 - 4 k^4 / (k^2 + s)
};
std::span<const EnumName<RobustLoss>> EnumNames(RobustLoss);

// Back-ends minimise the same cost and agree to < 1e-4 mm on 20k synthetic epochs
// (solve_benchmark). The own Newton solver is the default because it is the fastest (measured on
// the 2-core CI-class machine, proposed, solve only, median/p99 us: Newton 4.1/6.7, TinySolver
// 9.6/26.9, ceres::Solve 27.7/63.6) and, with Huber active on all four CLAS blocks, the only one
// that still terminates by convergence on every epoch (Ceres hit the iteration limit on 2%,
// TinySolver on 10%, both within 4e-5 mm of the optimum; Newton 4.9/10.8 us, Ceres 134 us).
enum class Solver {
  kGaussNewton,  // own 12x12 Newton with the exact robust Hessian and a line search (default)
  kCeres,        // ceres::Solve, Levenberg-Marquardt, dense normal Cholesky, analytic functors
  kTinySolver,   // ceres::TinySolver on a 12-parameter dense functor
};
std::span<const EnumName<Solver>> EnumNames(Solver);

// How the control point is formed from the antennas and the lever arms B_i = -p_JA(i).
enum class ControlPointModel {
  kYaw,       // the paper: x_i + Rz(yaw) B_i; exact on level ground, errs by |B_i| * pitch on slopes
  kYawPitch,  // x_i + Rz(yaw) Ry(-pitch) B_i with each section's pitch from its antenna pair
              // (roll is not observable from two antennas; exact for antennas on the centreline)
  kAttitude,  // each section's full attitude: pitch along its pair, roll about it from the shared
              // joint (core/truck_state.h); exact where the rolls are observable
};
std::span<const EnumName<ControlPointModel>> EnumNames(ControlPointModel);


// Tilt of the two sections that a control-point model does not estimate, as a model error of the
// control point (covariance.h, ControlPointModelCovariance). Entries: front roll, front pitch,
// rear roll, rear pitch (rad, 1 sigma about each section's own x and y axes).
using SectionTiltSigmas = std::array<double, 4>;

struct MethodOptions {
  std::string name;                  // e.g. "proposed"; used in files, must be non-empty
  bool use_clas = false;             // CLAS position factors (status float or fix)
  bool use_rtk = false;              // reference-station RTK position factors (float or fix)
  bool use_moving_base = false;      // moving-base baseline factors (status fix only)
  bool use_baseline_length = false;  // |x2 - x1| = L12 and |x4 - x3| = L34 priors
  // Moving-base float solutions too, weighted by their reported covariance (the paper: fixes only).
  // They never feed the temporal memory, which keeps fixed values only.
  bool use_float_baselines = false;
  // The articulated truck's joint: the front pair and the rear pair must put it at one place
  // (factors.h, kHinge), up to the tilts the level sections ignore. Not in the paper.
  bool use_hinge = false;
  RobustLoss clas_loss = RobustLoss::kHuber;
  double clas_loss_sigmas = 2.8;     // 95% point of the norm of a 3-D standard normal
  RobustLoss rtk_loss = RobustLoss::kHuber;
  double rtk_loss_sigmas = 2.8;
  RobustLoss moving_base_loss = RobustLoss::kNone;  // the paper: no kernel on moving base
  double moving_base_loss_sigmas = 2.8;
  RobustLoss baseline_length_loss = RobustLoss::kNone;
  double baseline_length_loss_sigmas = 3.0;  // 1-D block: 3 sigma

  // Wrong-fix defences, all off by default so the three named methods stay the paper's.
  // A wrong fix is reported as fixed with a small covariance; these checks use what the truck
  // guarantees instead of the receiver's word. Every test is a chi-square test on whitened
  // residuals at a stated false-alarm probability per test (1-D or 3-D), so one setting serves
  // all factors. Factors that fail get the verdict kRejected and the epoch is solved without them.
  //  - check_baseline_length: |b12|, |b34| of fixed rigid pairs against the layout's lengths;
  //  - check_loop_closure: the four triangles of the six baselines (three independent); a single
  //    wrong baseline breaks exactly the two triangles it belongs to and is identified as their
  //    common edge; several candidates that explain the failures equally are all rejected;
  //  - check_hinge_radius: each rear antenna reached through a cross baseline from a front antenna
  //    must lie at its layout distance from the articulation joint, located in the front pair's
  //    frame (yaw and pitch of b12; the joint lets the rear section turn and roll about it);
  //  - check_temporal: a fixed baseline may not move against its last accepted value by more than
  //    the truck can rotate it (|b| * rate limit * dt) plus noise; state kept: last accepted
  //    baseline per pair (deterministic, depends only on the epochs solved so far);
  //  - chi2_gate: after a first solve the factor (CLAS, RTK or moving base) with the largest
  //    whitened residual beyond the chi-square threshold is excluded and the epoch re-solved, at
  //    most gate_max_rejections times.
  bool check_baseline_length = false;
  bool check_loop_closure = false;
  bool check_hinge_radius = false;
  bool check_temporal = false;
  double consistency_false_alarm = 1e-6;    // per check; chi-square quantile of 1-D or 3-D
  double hinge_model_tolerance_m = 0.03;    // added in quadrature: section roll, joint height
  double max_yaw_rate_radps = 0.6;          // ADT: v / R_min = 15 m/s / 25 m; figure-8 ~0.15
  double max_articulation_rate_radps = 0.44;  // 25 deg/s hydraulic limit (FACTS.md)
  double temporal_max_gap_sec = 1.0;        // older references are not compared
  bool chi2_gate = false;
  double gate_false_alarm = 1e-4;           // per factor and epoch
  int gate_max_rejections = 2;

  // Antenna-centric fault-hypothesis search (fault_search.h), the recommended defence: it
  // replaces the checks and the gate above when on. The CLAS factors are weighted by their
  // independent part ((1 - shared fraction) of the reported variance; the common part cancels
  // in the relative geometry) so the chi-square test is honest; priors per fault event.
  bool fault_search = false;
  double search_false_alarm = 1e-4;        // chi-square test of the chosen set, per epoch
  double search_cost_per_dim = 4.0;        // score cost of each excluded residual dimension
  double prior_pair_fault = 1e-3;          // a fixed baseline is a wrong fix
  double prior_antenna_fault = 1e-3;       // every baseline through one antenna (slip, stale base)
  // A fixed CLAS solution is wrong. Below the antenna event's prior by more than its extra
  // excluded dimensions cost, so that when one antenna's CLAS and its three baselines disagree
  // and the geometry cannot tell which (offset across the rigid pair), the CLAS is kept.
  double prior_clas_fault = 1e-9;
  double prior_low_ratio = 5.0;            // ratio below this (but fixed) ...
  double prior_low_ratio_factor = 10.0;    // ... multiplies the pair prior
  int prior_few_satellites = 6;            // ns at most this ...
  double prior_few_satellites_factor = 10.0;  // ... multiplies the prior (FACTS.md: >= 97 % wrong)
  double prior_base_age_factor = 100.0;    // a fix against an old base epoch (age > 0)
  // Temporal memory of the search: the relative geometry of the four antennas (rigid sections,
  // a hinge) moves smoothly at 10 Hz, so the last two chosen solutions predict it to mm-cm. A
  // wrong fix that starts shifts the geometry of the hypothesis that keeps it; the one that
  // drops it stays continuous. The prediction's chi-square enters the test and the score (it
  // tells a wrong CLAS across a rigid pair from three wrong baselines, which one epoch cannot);
  // a prediction that no hypothesis matches is stale and ignored (fault_search.h).
  bool search_temporal = true;
  double search_temporal_max_gap_sec = 0.5;  // older solutions predict nothing
  double search_temporal_sigma_m = 0.01;     // per antenna: motion + noise not in the covariance
  // Held faults: a measurement the search excluded for an offset beyond its test is excluded
  // before the search at the next epochs while it stays nearer that offset than no offset (a
  // wrong fix holds until a re-fix); released after this many epochs nearer none.
  bool search_hold = true;
  int search_hold_release_epochs = 5;
  // Stale base: baselines computed against an old epoch of their base are off by the base's
  // displacement over that age. When the search drops the baselines of one base, they are put
  // back corrected by that displacement from the estimator's own track of the base (age as
  // reported, else fitted along the track), if the corrected set passes the test.
  bool search_stale_base_compensation = true;
  // A held wrong fix of a baseline is an integer ambiguity error: a constant offset until a
  // re-fix. Its offset is taken at the onset against the predicted geometry (mm, not the CLAS
  // the search falls back to), and a held baseline through an antenna no measured baseline ties
  // is used corrected by it while the corrected set passes the test and the prediction (output
  // only: the memory keeps the solution without it).
  bool search_hold_compensation = true;

  template <class V>
  void VisitFields(V& v) {
    v("name", name, Field("", "method name used in files and reports"));
    v("use_clas", use_clas, Field("", "add CLAS position factors (status float or fix)"));
    v("use_rtk", use_rtk, Field("", "add reference-station RTK position factors (float or fix)"));
    v("use_moving_base", use_moving_base, Field("", "add moving-base baseline factors (status fix)"));
    v("use_baseline_length", use_baseline_length, Field("", "add the rigid 1-2 and 3-4 length priors"));
    v("use_float_baselines", use_float_baselines,
      Field("", "with use_moving_base: also use float baselines, weighted by their reported covariance"));
    v("use_hinge", use_hinge,
      Field("", "add the joint factor: both sections put the articulation joint at one place (not in the paper)"));
    v("clas_loss", clas_loss, Field("", "robust kernel on the CLAS blocks"));
    v("clas_loss_sigmas", clas_loss_sigmas,
      Field("sigma", "kernel threshold in whitened sigmas (2.8 = 95% of a 3-D block)").Positive());
    v("rtk_loss", rtk_loss, Field("", "robust kernel on the RTK blocks"));
    v("rtk_loss_sigmas", rtk_loss_sigmas, Field("sigma", "kernel threshold, whitened sigmas").Positive());
    v("moving_base_loss", moving_base_loss, Field("", "robust kernel on the moving-base blocks"));
    v("moving_base_loss_sigmas", moving_base_loss_sigmas,
      Field("sigma", "kernel threshold, whitened sigmas").Positive());
    v("baseline_length_loss", baseline_length_loss, Field("", "robust kernel on the length priors"));
    v("baseline_length_loss_sigmas", baseline_length_loss_sigmas,
      Field("sigma", "kernel threshold, whitened sigmas (1-D)").Positive());
    v("check_baseline_length", check_baseline_length,
      Field("", "defence: reject fixed 1-2 / 3-4 baselines whose length disagrees with the layout"));
    v("check_loop_closure", check_loop_closure,
      Field("", "defence: triangle closure of the six baselines; identify and reject the wrong one"));
    v("check_hinge_radius", check_hinge_radius,
      Field("", "defence: rear antennas via cross baselines at their layout distance from the joint"));
    v("check_temporal", check_temporal,
      Field("", "defence: reject baseline jumps against the last accepted value beyond the truck's rates"));
    v("consistency_false_alarm", consistency_false_alarm,
      Field("-", "false-alarm probability of each consistency check (chi-square, 1-D or 3-D)").Range(1e-15, 0.5));
    v("hinge_model_tolerance_m", hinge_model_tolerance_m,
      Field("m", "hinge-radius check: model error added in quadrature (roll, joint height)").NonNegative());
    v("max_yaw_rate_radps", max_yaw_rate_radps, Field("rad/s", "temporal check: largest section yaw rate").Positive());
    v("max_articulation_rate_radps", max_articulation_rate_radps,
      Field("rad/s", "temporal check: largest articulation rate (25 deg/s)").Positive());
    v("temporal_max_gap_sec", temporal_max_gap_sec,
      Field("s", "temporal check: last accepted baseline older than this is not compared").Positive());
    v("chi2_gate", chi2_gate, Field("", "defence: chi-square gate of each factor after a first solve, re-solve"));
    v("gate_false_alarm", gate_false_alarm,
      Field("-", "chi-square gate: false-alarm probability per factor and epoch").Range(1e-15, 0.5));
    v("gate_max_rejections", gate_max_rejections, Field("-", "chi-square gate: most factors excluded per epoch").Min(1));
    v("fault_search", fault_search,
      Field("", "defence: antenna-centric fault-hypothesis search (none / pair / antenna / CLAS / two of these)"));
    v("search_false_alarm", search_false_alarm,
      Field("-", "fault search: chi-square test of the chosen measurement set, per epoch").Range(1e-15, 0.5));
    v("search_cost_per_dim", search_cost_per_dim,
      Field("-", "fault search: score cost per excluded residual dimension (a correct 3-D factor is kept)").Min(0.0));
    v("prior_pair_fault", prior_pair_fault, Field("-", "fault search: prior of a wrong fixed baseline").Range(1e-12, 0.5));
    v("prior_antenna_fault", prior_antenna_fault,
      Field("-", "fault search: prior of a fault on every baseline through one antenna").Range(1e-12, 0.5));
    v("prior_clas_fault", prior_clas_fault, Field("-", "fault search: prior of a wrong CLAS fix").Range(1e-12, 0.5));
    v("prior_low_ratio", prior_low_ratio, Field("-", "fault search: a fixed ratio below this raises the pair prior").Min(0.0));
    v("prior_low_ratio_factor", prior_low_ratio_factor, Field("-", "fault search: that factor").Min(1.0));
    v("prior_few_satellites", prior_few_satellites, Field("-", "fault search: ns at most this raises the prior").Min(0));
    v("prior_few_satellites_factor", prior_few_satellites_factor, Field("-", "fault search: that factor").Min(1.0));
    v("prior_base_age_factor", prior_base_age_factor,
      Field("-", "fault search: a fix with reported base age > 0 multiplies the pair prior").Min(1.0));
    v("search_temporal", search_temporal,
      Field("", "fault search: the last two chosen solutions predict the relative geometry (temporal memory)"));
    v("search_temporal_max_gap_sec", search_temporal_max_gap_sec,
      Field("s", "fault search: solutions older than this predict nothing").Positive());
    v("search_temporal_sigma_m", search_temporal_sigma_m,
      Field("m", "fault search: per-antenna sigma of the prediction beyond its covariance").Positive());
    v("search_hold", search_hold,
      Field("", "fault search: a measurement excluded for an offset stays excluded while it keeps that offset"));
    v("search_hold_release_epochs", search_hold_release_epochs,
      Field("-", "fault search: a held fault is released after this many epochs nearer no offset").Min(1));
    v("search_stale_base_compensation", search_stale_base_compensation,
      Field("", "fault search: dropped baselines of one base are used corrected by the base's own displacement "
                "over the base age (reported, else fitted along the estimator's track) when that passes the test"));
    v("search_hold_compensation", search_hold_compensation,
      Field("", "fault search: a held baseline fault is used corrected by its offset against the geometry predicted "
                "at its onset, while that passes the test and the prediction"));
  }
  bool IsValid(std::string* why) const;
};

MethodOptions ClasOnlyMethod();      // "clas_only": CLAS factors only
MethodOptions ProposedMethod();      // "proposed": CLAS + moving base + baseline length
MethodOptions RtkReferenceMethod();  // "rtk_reference": RTK + moving base + baseline length
// "proposed_robust": proposed + the antenna-centric fault-hypothesis search (fault_search.h).
MethodOptions ProposedRobustMethod();

struct EstimatorOptions {
  std::vector<MethodOptions> methods = {ClasOnlyMethod(), ProposedMethod(), RtkReferenceMethod()};
  double baseline_length_sigma_m = 0.01;  // the paper: variance 0.01^2 m^2
  Solver solver = Solver::kGaussNewton;
  ControlPointModel control_point_model = ControlPointModel::kYaw;
  // kAttitude: the weak roll prior and the joint-mismatch sigma it is weighed against (with the
  // epoch's antenna covariance added), core/truck_state.h's AttitudeOptions.
  double attitude_roll_prior_sigma_rad = 0.1;  // a truck rolls a few degrees: weak
  double attitude_joint_mismatch_sigma_m = 1e-4;
  // Control-point model error (covariance.h): the sections' roll and pitch the model ignores,
  // standing and moving (interpolated in the measured speed like the CLAS fractions; unknown
  // speed: the larger), and the correlation of the two sections' same-axis tilts. Defaults: the
  // truck's body tilt on the default scenarios (truth over 120 s, identical for every seed, RMS):
  // static pitch 0.519 deg on both sections, no roll; figure-8 front roll 1.096 / pitch 0.380,
  // rear roll 0.030 / pitch 0.664 deg. Correlation 1: the static pitches are equal and the
  // figure-8 pitches share their sign (mean 0.37 / 0.66 deg).
  SectionTiltSigmas control_point_tilt_sigma_rad = {0.0, 0.009058, 0.0, 0.009058};
  SectionTiltSigmas control_point_tilt_sigma_moving_rad = {0.019129, 0.006632, 0.000524, 0.011589};
  double control_point_tilt_correlation = 1.0;
  // The hinge factor (MethodOptions::use_hinge): its covariance is the joint mismatch these tilts
  // make (both sections taken level) plus this sigma per axis (lever-arm survey, joint play).
  double hinge_sigma_m = 0.01;
  int max_iterations = 50;
  // Converged when the largest position update is below this (m) or the gradient is negligible.
  double step_tolerance_m = 1e-10;
  double gradient_tolerance = 1e-12;   // on the whitened gradient, max norm
  // Reported covariances: a sigma below the floor is raised to it (RTKLIB prints sd with 4
  // decimals, so 0.0000 arrives on good fixes; reason sigma_floor), one above the ceiling carries
  // no information and the factor is rejected (bad_data). Symmetry is checked relative to the
  // largest entry.
  double sigma_floor_m = 1e-3;
  double max_sigma_m = 1e3;
  double symmetry_tolerance = 1e-6;
  // Measurements farther than this from the origin of W are rejected (a corrupted coordinate).
  double max_abs_coordinate_m = 1e7;
  // Error model behind the output covariances (covariance.h): the estimate keeps each method's
  // weights, its reported covariance is that of the estimator under this model. Fractions of the
  // reported variance common to all antennas: CLAS when static and when moving (interpolated in
  // the speed the estimator measured over its last second, up to clas_moving_speed_mps), RTK.
  // The fraction is that of an antenna with the smallest reported variance among the epoch's
  // fixed CLAS solutions: the common error is one vector, so an antenna reporting more (site
  // multipath) carries the same common variance and a smaller share of its own (epoch_estimator).
  // Defaults derived from the default scenarios' calibration (kDefaultScenarioClasHorizontal,
  // multipath scale 1): 0.9700 static, 0.3639 moving.
  double clas_shared_fraction = SplitClasVariance(kDefaultScenarioClasHorizontal, 0.0).SharedFraction();
  double clas_shared_fraction_moving = SplitClasVariance(kDefaultScenarioClasHorizontal, 1.0).SharedFraction();
  double clas_moving_speed_mps = 1.0;
  double rtk_shared_fraction = 0.94;
  // Fraction of a fixed baseline's variance that comes from its two antennas' carrier errors
  // (shared by every baseline through that antenna); the rest is per pair. The emulator: 1.
  double moving_base_antenna_fraction = 1.0;
  // Motion prior, CLAS bias processes and window of the smoother methods (smoother.h).
  SmootherOptions smoother;

  template <class V>
  void VisitFields(V& v) {
    v("methods", methods, Field("", "named factor sets, each estimated on every epoch"));
    v("baseline_length_sigma_m", baseline_length_sigma_m,
      Field("m", "sigma of the baseline-length priors (paper: 0.01)").Positive());
    v("solver", solver, Field("", "gauss_newton (own Newton), ceres or tiny_solver"));
    v("control_point_model", control_point_model,
      Field("", "yaw (the paper's formula), yaw_pitch (adds each section's pitch) or attitude (pitch and roll)"));
    v("attitude_roll_prior_sigma_rad", attitude_roll_prior_sigma_rad,
      Field("rad", "control_point_model attitude: sigma of the weak prior on each section's roll").Positive());
    v("attitude_joint_mismatch_sigma_m", attitude_joint_mismatch_sigma_m,
      Field("m", "control_point_model attitude: sigma of the joint mismatch beside the antennas' covariance")
          .Positive());
    v("control_point_tilt_sigma_rad", control_point_tilt_sigma_rad,
      Field("rad", "control-point model error: [front roll, front pitch, rear roll, rear pitch] sigma the model ignores, standing (default: the default scenarios' truck)")
          .NonNegative());
    v("control_point_tilt_sigma_moving_rad", control_point_tilt_sigma_moving_rad,
      Field("rad", "the same when moving at clas_moving_speed_mps or faster; interpolated in the measured speed")
          .NonNegative());
    v("control_point_tilt_correlation", control_point_tilt_correlation,
      Field("-", "correlation of the two sections' same-axis tilts in the control-point model error").Fraction());
    v("hinge_sigma_m", hinge_sigma_m,
      Field("m", "hinge factor: sigma per axis beside the mismatch of the ignored tilts (survey, joint play)").Positive());
    v("max_iterations", max_iterations, Field("-", "iteration limit of every solver").Min(1));
    v("step_tolerance_m", step_tolerance_m, Field("m", "convergence: largest update").Positive());
    v("gradient_tolerance", gradient_tolerance, Field("-", "convergence: whitened gradient").Positive());
    v("sigma_floor_m", sigma_floor_m,
      Field("m", "reported sigmas below this are raised to it (reason sigma_floor), e.g. RTKLIB's printed 0.0000").Positive());
    v("max_sigma_m", max_sigma_m, Field("m", "largest accepted reported sigma (else rejected)").Positive());
    v("symmetry_tolerance", symmetry_tolerance,
      Field("-", "accepted |C - C^T| relative to max |C|").Positive());
    v("max_abs_coordinate_m", max_abs_coordinate_m,
      Field("m", "measurements farther from the origin are rejected").Positive());
    v("clas_shared_fraction", clas_shared_fraction,
      Field("-", "output covariance model: CLAS variance common to all antennas, share of the best antenna's, static (default scenarios: 0.970)").Fraction());
    v("clas_shared_fraction_moving", clas_shared_fraction_moving,
      Field("-", "the same while moving (default scenarios: 0.364); interpolated in the measured speed").Fraction());
    v("clas_moving_speed_mps", clas_moving_speed_mps,
      Field("m/s", "speed at which the moving CLAS fraction applies (emulator: 1)").Positive());
    v("rtk_shared_fraction", rtk_shared_fraction,
      Field("-", "output covariance model: reference RTK variance common to all antennas (emulator: 0.94)").Fraction());
    v("moving_base_antenna_fraction", moving_base_antenna_fraction,
      Field("-", "output covariance model: fixed-baseline variance from the two antennas' errors, rest per pair")
          .Fraction());
    v("smoother", smoother, Field("", "smoother methods (smoother_batch*, smoother_fixed_lag*): motion prior, CLAS biases, window"));
  }
  bool IsValid(std::string* why) const;
};

// The core rotation of a control-point model, and (kAttitude) the attitude solve's options for an
// epoch whose stacked-antenna covariance is `antenna_cov_m2` (may be null).
adt::ControlPointRotation RotationOf(ControlPointModel model);
adt::AttitudeOptions AttitudeOptionsOf(const EstimatorOptions& options, const Eigen::Matrix<double, 12, 12>* antenna_cov_m2);

}  // namespace adt::est
