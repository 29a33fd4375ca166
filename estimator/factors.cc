#include "estimator/factors.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace adt::est {

CovarianceCheck SqrtInformation(const Eigen::Matrix3d& cov, const EstimatorOptions& options,
                                Eigen::Matrix3d* sqrt_info) {
  if (!cov.allFinite()) return CovarianceCheck::kNotFinite;
  const double scale = cov.cwiseAbs().maxCoeff();
  const double floor2 = options.sigma_floor_m * options.sigma_floor_m;
  if (scale > 0.0 && (cov - cov.transpose()).cwiseAbs().maxCoeff() > options.symmetry_tolerance * scale) {
    return CovarianceCheck::kNotSymmetric;
  }
  Eigen::Matrix3d sym = 0.5 * (cov + cov.transpose());
  // Gershgorin discs bound the eigenvalues: when they lie inside [floor^2, max_sigma^2] the
  // eigen solve (most of this function's time) cannot change the outcome.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < 3; ++i) {
    const double off = std::abs(sym(i, (i + 1) % 3)) + std::abs(sym(i, (i + 2) % 3));
    lo = std::min(lo, sym(i, i) - off);
    hi = std::max(hi, sym(i, i) + off);
  }
  if (lo >= floor2 && hi <= options.max_sigma_m * options.max_sigma_m) {
    Eigen::LLT<Eigen::Matrix3d> llt(sym);
    if (llt.info() == Eigen::Success) {
      *sqrt_info = llt.matrixL().solve(Eigen::Matrix3d::Identity());
      return CovarianceCheck::kOk;
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(sym, Eigen::EigenvaluesOnly);  // vectors only when a floor is applied
  Eigen::Vector3d ev = eig.eigenvalues();
  if (ev(2) > options.max_sigma_m * options.max_sigma_m) return CovarianceCheck::kOutOfRange;
  CovarianceCheck result = CovarianceCheck::kOk;
  // An indefinite matrix is judged in correlation space, where the scales of the axes (a mm
  // horizontally, a cm vertically) do not hide a small variance's share: with the variances
  // (floored) as they are, R = S^-1 C S^-1. Rounding of printed terms leaves lambda_min(R) a little
  // below 0 (> -0.01): the floor below is enough. Beyond, the cross terms are not those of a
  // covariance (RTKLIB prints correlations up to 10 on good fixes): R moves toward I,
  // I + alpha (R - I) with alpha = 1 / (1 - lambda_min(R)), the least shrinkage that makes it
  // positive semidefinite, and the floor makes it definite. Flooring such a matrix instead would
  // move its negative eigenvalue into the small variances (0.9 mm printed, 3.6 mm used).
  if (ev(0) < 0.0) {
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i) {
      if (!(sym(i, i) >= -floor2)) return CovarianceCheck::kNotPositiveDefinite;
      s(i) = std::sqrt(std::max(sym(i, i), floor2));
    }
    Eigen::Matrix3d r = s.cwiseInverse().asDiagonal() * sym * s.cwiseInverse().asDiagonal();
    r.diagonal().setOnes();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig_r;
    eig_r.computeDirect(r, Eigen::EigenvaluesOnly);
    const double mu = eig_r.eigenvalues()(0);
    if (mu < -0.01) {
      const double alpha = 1.0 / (1.0 - mu);
      sym = s.asDiagonal() * (Eigen::Matrix3d::Identity() + alpha * (r - Eigen::Matrix3d::Identity())) * s.asDiagonal();
      sym = 0.5 * (sym + sym.transpose()).eval();
      eig.computeDirect(sym, Eigen::EigenvaluesOnly);
      ev = eig.eigenvalues();
      result = CovarianceCheck::kShrunk;
    }
  }
  // A reported value at the floor itself (the emulator floors at 1 mm too) is not "floored":
  // the eigen solver may return it a few ulps low.
  if (!(ev(0) >= floor2 * (1.0 - 1e-9))) {
    eig.computeDirect(sym, Eigen::ComputeEigenvectors);
    sym = eig.eigenvectors() * eig.eigenvalues().cwiseMax(floor2).asDiagonal() * eig.eigenvectors().transpose();
    sym = 0.5 * (sym + sym.transpose()).eval();
    if (result == CovarianceCheck::kOk) result = CovarianceCheck::kFloored;
  }
  // cov = L L^T  =>  cov^-1 = L^-T L^-1, so W = L^-1.
  Eigen::LLT<Eigen::Matrix3d> llt(sym);
  if (llt.info() != Eigen::Success) return CovarianceCheck::kNotPositiveDefinite;
  *sqrt_info = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  return result;
}

std::string_view ToString(FactorKind kind) {
  switch (kind) {
    case FactorKind::kClas: return "clas";
    case FactorKind::kRtk: return "rtk";
    case FactorKind::kMovingBase: return "moving_base";
    case FactorKind::kLength: return "length";
    case FactorKind::kHinge: return "hinge";
  }
  return "?";
}

int NumSlots(FactorKind kind) {
  switch (kind) {
    case FactorKind::kClas:
    case FactorKind::kRtk: return kNumAntennas;
    case FactorKind::kMovingBase: return kNumPairs;
    case FactorKind::kLength: return 2;
    case FactorKind::kHinge: return 1;
  }
  return 0;
}

int SlotIndex(FactorId id) {
  int slot = 0;
  for (int k = 0; k < static_cast<int>(id.kind); ++k) slot += NumSlots(static_cast<FactorKind>(k));
  return slot + id.index;
}

FactorId SlotId(int slot) {
  for (int k = 0; k < kNumFactorKinds; ++k) {
    const FactorKind kind = static_cast<FactorKind>(k);
    if (slot < NumSlots(kind)) return FactorId{kind, slot};
    slot -= NumSlots(kind);
  }
  return FactorId{};
}

FactorVerdict& VerdictOf(adt::StateEstimate* e, FactorId id) {
  switch (id.kind) {
    case FactorKind::kClas: return e->clas_verdict[id.index];
    case FactorKind::kRtk: return e->rtk_verdict[id.index];
    case FactorKind::kMovingBase: return e->moving_base_verdict[id.index];
    case FactorKind::kHinge: return e->hinge_verdict;
    case FactorKind::kLength: break;
  }
  return e->length_verdict[id.index];
}

adt::FactorReason& ReasonOf(adt::StateEstimate* e, FactorId id) {
  switch (id.kind) {
    case FactorKind::kClas: return e->clas_reason[id.index];
    case FactorKind::kRtk: return e->rtk_reason[id.index];
    case FactorKind::kMovingBase: return e->moving_base_reason[id.index];
    case FactorKind::kHinge: return e->hinge_reason;
    case FactorKind::kLength: break;
  }
  return e->length_reason[id.index];
}

// The one definition of every residual. The arithmetic is written exactly as the Newton
// back-end's accumulation expects (epoch_problem.cc), which keeps results bit-identical.
void Factor::Evaluate(const StateVector& x, double* r, Eigen::Matrix3d* j) const {
  switch (id.kind) {
    case FactorKind::kClas:
    case FactorKind::kRtk: {
      Eigen::Map<Eigen::Vector3d> rv(r);
      rv = sqrt_info * (x.segment<3>(3 * variables[0]) - z);
      if (j != nullptr) j[0] = sqrt_info;
      return;
    }
    case FactorKind::kMovingBase: {
      Eigen::Map<Eigen::Vector3d> rv(r);
      rv = sqrt_info * (x.segment<3>(3 * variables[1]) - x.segment<3>(3 * variables[0]) - z);
      if (j != nullptr) {
        j[0] = -sqrt_info;
        j[1] = sqrt_info;
      }
      return;
    }
    case FactorKind::kLength: {
      const Eigen::Vector3d d = x.segment<3>(3 * variables[1]) - x.segment<3>(3 * variables[0]);
      const double n = d.norm();
      r[0] = (n - length_m) * inv_sigma;
      if (j != nullptr) {
        const Eigen::Vector3d u = n > 1e-12 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
        const Eigen::Vector3d jb = u * inv_sigma;
        j[0].setZero();
        j[1].setZero();
        j[0].row(0) = -jb.transpose();
        j[1].row(0) = jb.transpose();
      }
      return;
    }
    case FactorKind::kHinge: {
      Eigen::Matrix<double, 3, 6> jf, jr;
      const Eigen::Vector3d d = adt::SectionJoint(x.segment<3>(0), x.segment<3>(3), levers[0], j != nullptr ? &jf : nullptr) -
                                adt::SectionJoint(x.segment<3>(6), x.segment<3>(9), levers[1], j != nullptr ? &jr : nullptr);
      Eigen::Map<Eigen::Vector3d> rv(r);
      rv = sqrt_info * d;
      if (j != nullptr) {
        j[0] = sqrt_info * jf.leftCols<3>();
        j[1] = sqrt_info * jf.rightCols<3>();
        j[2] = -(sqrt_info * jr.leftCols<3>());
        j[3] = -(sqrt_info * jr.rightCols<3>());
      }
      return;
    }
  }
}

double Factor::SquaredNorm(const StateVector& x) const {
  double r[kMaxFactorDim];
  Evaluate(x, r, nullptr);
  return dim == 3 ? Eigen::Map<const Eigen::Vector3d>(r).squaredNorm() : r[0] * r[0];
}

Factor PositionFactor(FactorKind kind, int antenna, const Eigen::Vector3d& z_W, const Eigen::Matrix3d& sqrt_info,
                      const RobustKernel& kernel) {
  Factor f;
  f.id = FactorId{kind, antenna};
  f.dim = 3;
  f.num_variables = 1;
  f.variables = {antenna, antenna};
  f.z = z_W;
  f.sqrt_info = sqrt_info;
  f.kernel = kernel;
  return f;
}

Factor MovingBaseFactor(int pair, const Eigen::Vector3d& b_W, const Eigen::Matrix3d& sqrt_info,
                        const RobustKernel& kernel) {
  Factor f;
  f.id = FactorId{FactorKind::kMovingBase, pair};
  f.dim = 3;
  f.num_variables = 2;
  f.variables = {kPairs[pair].base, kPairs[pair].rover};
  f.relative = true;
  f.z = b_W;
  f.sqrt_info = sqrt_info;
  f.kernel = kernel;
  return f;
}

Factor LengthFactor(int index, int a, int b, double length_m, double sigma_m, const RobustKernel& kernel) {
  Factor f;
  f.id = FactorId{FactorKind::kLength, index};
  f.dim = 1;
  f.num_variables = 2;
  f.variables = {a, b};
  f.relative = true;
  f.length_m = length_m;
  f.inv_sigma = 1.0 / sigma_m;
  f.kernel = kernel;
  return f;
}

Factor HingeFactor(const adt::AntennaLayout& layout, const Eigen::Matrix3d& sqrt_info, const RobustKernel& kernel) {
  Factor f;
  f.id = FactorId{FactorKind::kHinge, 0};
  f.dim = 3;
  f.num_variables = kNumAntennas;
  f.variables = {0, 1, 2, 3};
  f.sqrt_info = sqrt_info;
  f.levers = {adt::SectionLeverOf(layout, 0), adt::SectionLeverOf(layout, 1)};
  f.kernel = kernel;
  return f;
}

FactorCost::FactorCost(const Factor& factor) : factor_(factor) {
  set_num_residuals(factor.dim);
  for (int v = 0; v < factor.num_variables; ++v) mutable_parameter_block_sizes()->push_back(3);
}

bool FactorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  // The factor reads its variables from a 12-vector: scatter the blocks into one.
  StateVector x = StateVector::Zero();
  for (int v = 0; v < factor_.num_variables; ++v) {
    x.segment<3>(3 * factor_.variables[v]) = Eigen::Map<const Eigen::Vector3d>(parameters[v]);
  }
  Eigen::Matrix3d j[kMaxFactorVariables];
  factor_.Evaluate(x, residuals, jacobians != nullptr ? j : nullptr);
  if (jacobians == nullptr) return true;
  for (int v = 0; v < factor_.num_variables; ++v) {
    if (jacobians[v] == nullptr) continue;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> out(jacobians[v], factor_.dim, 3);
    out = j[v].topRows(factor_.dim);
  }
  return true;
}

}  // namespace adt::est
