// The paper's three factor types as Ceres cost functions with analytic Jacobians, whitening
// inside (STYLE.md 5), plus the helpers that turn a reported covariance into a square-root
// information matrix (and reject bad ones) and a kernel into a ceres::LossFunction.
//
//   PositionFactor      r = W (x_i - z)                 CLAS or reference-station RTK, 3 x [3]
//   MovingBaseFactor    r = W (x_rover - x_base - b)    b = p(rover) - p(base), 3 x [3, 3]
//   BaselineLengthFactor r = (|x_b - x_a| - L) / sigma  rigid pairs 1-2 and 3-4, 1 x [3, 3]
//
// W is lower triangular (W = L^-1 for C = L L^T) with W^T W = C^-1 (C the reported covariance), so |r|^2 is the
// Mahalanobis norm and robust thresholds are in sigmas.
//
// Usage:
//   Eigen::Matrix3d W;
//   if (SqrtInformation(cov_W, options, &W) == CovarianceCheck::kOk)
//     problem.AddResidualBlock(PositionFactor::Create(z_W, W), new KernelLoss(kernel), x_i);
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>

#include "estimator/estimator_options.h"
#include "estimator/robust_kernel.h"

namespace adt::est {

enum class CovarianceCheck {
  kOk,
  kNotFinite,
  kNotSymmetric,
  kNotPositiveDefinite,  // includes zero and negative covariances
  kOutOfRange,           // a sigma below options.min_sigma_m or above options.max_sigma_m
};

// Square-root information W (lower triangular, W^T W = cov^-1) of a reported 3x3 covariance in
// m^2, or the reason it was refused (then *sqrt_info is untouched).
CovarianceCheck SqrtInformation(const Eigen::Matrix3d& cov, const EstimatorOptions& options,
                                Eigen::Matrix3d* sqrt_info);

class PositionFactor final : public ceres::SizedCostFunction<3, 3> {
 public:
  // z_W: measured antenna position (m); sqrt_info: W (1/m).
  static ceres::CostFunction* Create(const Eigen::Vector3d& z_W, const Eigen::Matrix3d& sqrt_info) {
    return new PositionFactor(z_W, sqrt_info);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  PositionFactor(const Eigen::Vector3d& z_W, const Eigen::Matrix3d& sqrt_info) : z_W_(z_W), sqrt_info_(sqrt_info) {}
  const Eigen::Vector3d z_W_;
  const Eigen::Matrix3d sqrt_info_;
};

class MovingBaseFactor final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  // Parameter blocks in the order (x_base, x_rover); b_W = measured p(rover) - p(base) (m).
  static ceres::CostFunction* Create(const Eigen::Vector3d& b_W, const Eigen::Matrix3d& sqrt_info) {
    return new MovingBaseFactor(b_W, sqrt_info);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  MovingBaseFactor(const Eigen::Vector3d& b_W, const Eigen::Matrix3d& sqrt_info) : b_W_(b_W), sqrt_info_(sqrt_info) {}
  const Eigen::Vector3d b_W_;
  const Eigen::Matrix3d sqrt_info_;
};

class BaselineLengthFactor final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  // Parameter blocks (x_a, x_b); length_m = the known |x_b - x_a|; sigma_m > 0. When the two
  // estimates coincide the direction is undefined and the Jacobian is set to zero.
  static ceres::CostFunction* Create(double length_m, double sigma_m) {
    return new BaselineLengthFactor(length_m, sigma_m);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  BaselineLengthFactor(double length_m, double sigma_m) : length_m_(length_m), inv_sigma_(1.0 / sigma_m) {}
  const double length_m_;
  const double inv_sigma_;
};

// A RobustKernel as a ceres::LossFunction (Ceres owns it when passed to AddResidualBlock).
class KernelLoss final : public ceres::LossFunction {
 public:
  explicit KernelLoss(const RobustKernel& kernel) : kernel_(kernel) {}
  void Evaluate(double s, double rho[3]) const override { kernel_.Evaluate(s, rho); }

 private:
  const RobustKernel kernel_;
};

}  // namespace adt::est
