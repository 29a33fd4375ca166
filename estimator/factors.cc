#include "estimator/factors.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

namespace adt::est {
namespace {
using Mat3RowMap = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
using Vec3Map = Eigen::Map<Eigen::Vector3d>;
}  // namespace

CovarianceCheck SqrtInformation(const Eigen::Matrix3d& cov, const EstimatorOptions& options,
                                Eigen::Matrix3d* sqrt_info) {
  if (!cov.allFinite()) return CovarianceCheck::kNotFinite;
  const double scale = cov.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return CovarianceCheck::kNotPositiveDefinite;
  if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > options.symmetry_tolerance * scale) {
    return CovarianceCheck::kNotSymmetric;
  }
  const Eigen::Matrix3d sym = 0.5 * (cov + cov.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(sym, Eigen::EigenvaluesOnly);
  const double min_ev = eig.eigenvalues()(0);
  const double max_ev = eig.eigenvalues()(2);
  if (!(min_ev > 0.0)) return CovarianceCheck::kNotPositiveDefinite;
  if (min_ev < options.min_sigma_m * options.min_sigma_m || max_ev > options.max_sigma_m * options.max_sigma_m) {
    return CovarianceCheck::kOutOfRange;
  }
  // cov = L L^T  =>  cov^-1 = L^-T L^-1, so W = L^-1.
  Eigen::LLT<Eigen::Matrix3d> llt(sym);
  if (llt.info() != Eigen::Success) return CovarianceCheck::kNotPositiveDefinite;
  *sqrt_info = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  return CovarianceCheck::kOk;
}

bool PositionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> x(parameters[0]);
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = sqrt_info_ * (x - z_W_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Mat3RowMap j(jacobians[0]);
    j = sqrt_info_;
  }
  return true;
}

bool MovingBaseFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> x_base(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> x_rover(parameters[1]);
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = sqrt_info_ * (x_rover - x_base - b_W_);
  if (jacobians != nullptr) {
    if (jacobians[0] != nullptr) { Mat3RowMap j(jacobians[0]); j = -sqrt_info_; }
    if (jacobians[1] != nullptr) { Mat3RowMap j(jacobians[1]); j = sqrt_info_; }
  }
  return true;
}

bool BaselineLengthFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> x_a(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> x_b(parameters[1]);
  const Eigen::Vector3d d = x_b - x_a;
  const double n = d.norm();
  residuals[0] = (n - length_m_) * inv_sigma_;
  if (jacobians != nullptr) {
    const Eigen::Vector3d u = n > 1e-12 ? Eigen::Vector3d(d * (inv_sigma_ / n)) : Eigen::Vector3d::Zero();
    if (jacobians[0] != nullptr) { Vec3Map j(jacobians[0]); j = -u; }
    if (jacobians[1] != nullptr) { Vec3Map j(jacobians[1]); j = u; }
  }
  return true;
}

}  // namespace adt::est
