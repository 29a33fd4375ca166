// The factors of the per-epoch problem: ONE definition per factor kind (id, dimension, the
// antennas it depends on, one Evaluate of whitened residual + Jacobian, kernel), consumed by the
// own Newton back-end, ceres::TinySolver and ceres::Solve (through FactorCost) alike, plus the
// helper that turns a reported covariance into a square-root information matrix.
//
//   kClas, kRtk    r = W (x_i - z)                  3-D, variables [i]      position solutions
//   kMovingBase    r = W (x_rover - x_base - b)     3-D, variables [base, rover]
//   kLength        r = (|x_b - x_a| - L) / sigma    1-D, variables [a, b]   rigid pairs 1-2, 3-4
//   kHinge         r = W (J_F(x1, x2) - J_R(x3, x4)) 3-D, variables [0..3]  both sections' joint
//                  (SectionJoint, core/truck_state.h; W from the tilts the level model ignores)
//
// W is lower triangular (W = L^-1 for C = L L^T) with W^T W = C^-1 (C the reported covariance),
// so |r|^2 is the Mahalanobis norm and robust thresholds are in sigmas.
// Adding a factor kind: a FactorKind value, its case in Factor::Evaluate, its options and its
// test (the numeric-Jacobian test of factors_test.cc runs over every kind).
//
// Usage:
//   Factor f = PositionFactor(FactorKind::kClas, /*antenna=*/0, z_W, W, kernel);
//   double r[kMaxFactorDim]; Eigen::Matrix3d j[kMaxFactorVariables];
//   f.Evaluate(x, r, j);                        // j[v] = d r / d x_(variables[v]), dim x 3 rows
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>

#include "core/antenna_layout.h"
#include "core/truck_state.h"
#include "core/types.h"
#include "estimator/estimator_options.h"
#include "estimator/robust_kernel.h"

namespace adt::est {

using StateVector = Eigen::Matrix<double, 12, 1>;
using StateMatrix = Eigen::Matrix<double, 12, 12>;

enum class CovarianceCheck {
  kOk,
  kFloored,              // usable after raising eigenvalues below sigma_floor_m^2 to the floor
  kShrunk,               // usable after shrinking indefinite correlations (then floored as kFloored)
  kNotFinite,
  kNotSymmetric,
  kNotPositiveDefinite,  // a variance below -sigma_floor_m^2 (indefinite cross terms are shrunk)
  kOutOfRange,           // a sigma above options.max_sigma_m
};
inline bool Usable(CovarianceCheck c) {
  return c == CovarianceCheck::kOk || c == CovarianceCheck::kFloored || c == CovarianceCheck::kShrunk;
}

// Square-root information W (lower triangular, W^T W = cov^-1) of a reported 3x3 covariance in
// m^2, or the reason it was refused (then *sqrt_info is untouched). Eigenvalues below
// options.sigma_floor_m^2 (RTKLIB prints sd with 4 decimals: 0.0000 on good fixes; printed cross
// terms can make the matrix slightly indefinite) are raised to the floor: kFloored. A matrix
// whose correlation matrix has an eigenvalue below -0.01 (beyond rounding) keeps its variances and
// has its correlations shrunk toward zero until it is positive semidefinite, then floored: kShrunk
// (RTKLIB's printed moving-base covariances of good open-sky fixes are indefinite 30 % of the
// time, nearly all beyond rounding; 4 % print a correlation above 1). Refused: non-finite,
// asymmetric, a sigma above options.max_sigma_m, or a variance below -floor^2.
CovarianceCheck SqrtInformation(const Eigen::Matrix3d& cov, const EstimatorOptions& options,
                                Eigen::Matrix3d* sqrt_info);

enum class FactorKind : std::uint8_t { kClas = 0, kRtk = 1, kMovingBase = 2, kLength = 3, kHinge = 4 };
inline constexpr int kNumFactorKinds = 5;
std::string_view ToString(FactorKind kind);

// A factor's identity across the estimator: kind + index (antenna for kClas / kRtk, pair index
// into kPairs for kMovingBase, 0 = pair 1-2 / 1 = pair 3-4 for kLength, 0 for kHinge).
struct FactorId {
  FactorKind kind = FactorKind::kClas;
  int index = 0;
  bool operator==(const FactorId&) const = default;
};
// Slot count of each kind, and a dense index over all slots (for per-factor tables).
int NumSlots(FactorKind kind);
inline constexpr int kNumFactorSlots = 2 * kNumAntennas + kNumPairs + 2 + 1;
int SlotIndex(FactorId id);
FactorId SlotId(int slot);

// The verdict and reason slots of a factor in a StateEstimate.
FactorVerdict& VerdictOf(adt::StateEstimate* estimate, FactorId id);
adt::FactorReason& ReasonOf(adt::StateEstimate* estimate, FactorId id);

inline constexpr int kMaxFactorDim = 3;
inline constexpr int kMaxFactorVariables = kNumAntennas;

struct Factor {
  FactorId id;
  int dim = 3;
  int num_variables = 1;
  std::array<int, kMaxFactorVariables> variables{};  // antenna indices 0..3 (the first num_variables)
  // The residual depends only on x(variables[1]) - x(variables[0]), so j[0] = -j[1] exactly:
  // the back-ends then form one Jacobian product instead of four (moving base, length).
  bool relative = false;
  // Measurement: position z (kClas, kRtk; relative to the problem's origin) or baseline b
  // (kMovingBase), whitened by sqrt_info; length_m and inv_sigma for kLength.
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sqrt_info = Eigen::Matrix3d::Identity();
  double length_m = 1.0;
  double inv_sigma = 1.0;
  std::array<adt::SectionLever, 2> levers{};  // kHinge: front and rear (SectionLeverOf)
  RobustKernel kernel;
  // Error model of the measurement in whitened units (covariance.h): total sd error_scale (0 for
  // an exact prior such as a rigid length), of which the variance fraction source_coef[k]^2 comes
  // from the shared error source source[k] (-1: none), the rest is the factor's own.
  double error_scale = 1.0;
  std::array<int, 2> source{-1, -1};
  std::array<double, 2> source_coef{};

  // Whitened residual r[0 .. dim) at x and, if j is not null, j[v] = d r / d x(variables[v])
  // (rows 0 .. dim of each 3x3). The length factor's direction is undefined when its two
  // antennas coincide: its Jacobian is zero there.
  void Evaluate(const StateVector& x, double* r, Eigen::Matrix3d* j) const;
  double SquaredNorm(const StateVector& x) const;
};

// Adds a relative factor's normal-equation block b at its four places: +b on the diagonal
// blocks of its two antennas, -b off them (b formed from its rover's Jacobian; the base's is -J).
inline void AddRelativeBlocks(const Factor& f, const Eigen::Matrix3d& b, StateMatrix* h) {
  const int i0 = 3 * f.variables[0], i1 = 3 * f.variables[1];
  h->block<3, 3>(i0, i0) += b;
  h->block<3, 3>(i0, i1) -= b;
  h->block<3, 3>(i1, i0) -= b;
  h->block<3, 3>(i1, i1) += b;
}

Factor PositionFactor(FactorKind kind, int antenna, const Eigen::Vector3d& z_W, const Eigen::Matrix3d& sqrt_info,
                      const RobustKernel& kernel);
Factor MovingBaseFactor(int pair, const Eigen::Vector3d& b_W, const Eigen::Matrix3d& sqrt_info,
                        const RobustKernel& kernel);
Factor LengthFactor(int index, int a, int b, double length_m, double sigma_m, const RobustKernel& kernel);
// The joint as the front pair puts it against the joint as the rear pair puts it, whitened by
// sqrt_info (of the mismatch the sections' unmodelled tilts make; HingeMismatchCovariance).
Factor HingeFactor(const adt::AntennaLayout& layout, const Eigen::Matrix3d& sqrt_info, const RobustKernel& kernel);

// A Factor as a ceres::CostFunction on its antennas' 3-D parameter blocks (in variables order).
class FactorCost final : public ceres::CostFunction {
 public:
  explicit FactorCost(const Factor& factor);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Factor factor_;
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
