#include "estimator/estimator_options.h"

#include <array>
#include <set>

namespace adt::est {

std::span<const EnumName<RobustLoss>> EnumNames(RobustLoss) {
  static constexpr std::array<EnumName<RobustLoss>, 5> kNames = {{
      {RobustLoss::kNone, "none"},
      {RobustLoss::kHuber, "huber"},
      {RobustLoss::kCauchy, "cauchy"},
      {RobustLoss::kGemanMcClure, "geman_mcclure"},
      {RobustLoss::kDcs, "dcs"},
  }};
  return kNames;
}

std::span<const EnumName<Solver>> EnumNames(Solver) {
  static constexpr std::array<EnumName<Solver>, 3> kNames = {{
      {Solver::kGaussNewton, "gauss_newton"},
      {Solver::kCeres, "ceres"},
      {Solver::kTinySolver, "tiny_solver"},
  }};
  return kNames;
}

std::span<const EnumName<ControlPointModel>> EnumNames(ControlPointModel) {
  static constexpr std::array<EnumName<ControlPointModel>, 3> kNames = {{
      {ControlPointModel::kYaw, "yaw"},
      {ControlPointModel::kYawPitch, "yaw_pitch"},
      {ControlPointModel::kAttitude, "attitude"},
  }};
  return kNames;
}

bool MethodOptions::IsValid(std::string* why) const {
  if (name.empty()) {
    *why = "method name must not be empty";
    return false;
  }
  if (!use_clas && !use_rtk) {
    *why = "method '" + name + "' needs an absolute factor: set use_clas or use_rtk";
    return false;
  }
  for (double k : {clas_loss_sigmas, rtk_loss_sigmas, moving_base_loss_sigmas, baseline_length_loss_sigmas}) {
    if (!(k > 0.0) || !(k < 1e6)) {
      *why = "method '" + name + "': robust thresholds must be in (0, 1e6) sigmas";
      return false;
    }
  }
  for (double pf : {consistency_false_alarm, gate_false_alarm}) {
    if (!(pf >= 1e-15) || !(pf <= 0.5)) {
      *why = "method '" + name + "': false-alarm probabilities must be in [1e-15, 0.5]";
      return false;
    }
  }
  if (!(hinge_model_tolerance_m >= 0.0) || !(max_yaw_rate_radps > 0.0) || !(max_articulation_rate_radps > 0.0) ||
      !(temporal_max_gap_sec > 0.0)) {
    *why = "method '" + name + "': hinge tolerance must be >= 0, rates and temporal gap > 0";
    return false;
  }
  if (gate_max_rejections < 1) {
    *why = "method '" + name + "': gate_max_rejections must be >= 1";
    return false;
  }
  return true;
}

MethodOptions ClasOnlyMethod() {
  MethodOptions m;
  m.name = "clas_only";
  m.use_clas = true;
  return m;
}

MethodOptions ProposedMethod() {
  MethodOptions m;
  m.name = "proposed";
  m.use_clas = true;
  m.use_moving_base = true;
  m.use_baseline_length = true;
  return m;
}

MethodOptions RtkReferenceMethod() {
  MethodOptions m;
  m.name = "rtk_reference";
  m.use_rtk = true;
  m.use_moving_base = true;
  m.use_baseline_length = true;
  return m;
}

MethodOptions ProposedRobustMethod() {
  MethodOptions m = ProposedMethod();
  m.name = "proposed_robust";
  m.fault_search = true;
  m.use_hinge = true;
  return m;
}

bool EstimatorOptions::IsValid(std::string* why) const {
  std::set<std::string> names;
  for (const MethodOptions& m : methods) {
    if (!m.IsValid(why)) return false;
    if (!names.insert(m.name).second) {
      *why = "method name '" + m.name + "' is used twice";
      return false;
    }
  }
  if (!(baseline_length_sigma_m > 0.0)) {
    *why = "baseline_length_sigma_m must be > 0";
    return false;
  }
  if (max_iterations < 1) {
    *why = "max_iterations must be >= 1";
    return false;
  }
  if (!(step_tolerance_m > 0.0) || !(gradient_tolerance > 0.0)) {
    *why = "step_tolerance_m and gradient_tolerance must be > 0";
    return false;
  }
  if (!(sigma_floor_m > 0.0) || !(max_sigma_m > sigma_floor_m)) {
    *why = "need 0 < sigma_floor_m < max_sigma_m";
    return false;
  }
  if (!(symmetry_tolerance > 0.0) || !(max_abs_coordinate_m > 0.0)) {
    *why = "symmetry_tolerance and max_abs_coordinate_m must be > 0";
    return false;
  }
  if (!smoother.IsValid(why)) return false;
  return true;
}

adt::ControlPointRotation RotationOf(ControlPointModel model) {
  switch (model) {
    case ControlPointModel::kYawPitch: return adt::ControlPointRotation::kYawTilt;
    case ControlPointModel::kAttitude: return adt::ControlPointRotation::kAttitude;
    case ControlPointModel::kYaw: break;
  }
  return adt::ControlPointRotation::kYaw;
}

adt::AttitudeOptions AttitudeOptionsOf(const EstimatorOptions& options, const Eigen::Matrix<double, 12, 12>* antenna_cov_m2) {
  adt::AttitudeOptions a;
  a.roll_prior_sigma_rad = options.attitude_roll_prior_sigma_rad;
  a.joint_mismatch_sigma_m = options.attitude_joint_mismatch_sigma_m;
  a.antenna_covariance_m2 = antenna_cov_m2;
  return a;
}

}  // namespace adt::est
