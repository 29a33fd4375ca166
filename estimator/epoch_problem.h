// One epoch's least-squares problem in a solver-neutral form, and the three solvers that
// minimise it. EpochEstimator (epoch_estimator.h) assembles it from a GnssEpoch; tests and the
// benchmark call the solvers directly to compare them on identical problems.
//
// Unknowns: the four antenna positions stacked into a 12-vector, relative to origin_W (the mean
// initial guess) so the solvers work on numbers of metres, not of kilometres. Antennas whose
// `active` flag is false are not unknowns of this epoch (no factor determines them): the solvers
// leave their entries unchanged.
//
// Cost = 0.5 * sum over blocks of rho(|r|^2), r the whitened residual (factors.h).
//
// Usage:
//   EpochProblem problem = ...;             // blocks filled, measurements relative to origin_W
//   StateVector x = initial_guess;          // relative to origin_W
//   SolveOutcome out = SolveNewton(problem, options, &x);
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/types.h"
#include "estimator/estimator_options.h"
#include "estimator/robust_kernel.h"

namespace adt::est {

using StateVector = Eigen::Matrix<double, 12, 1>;
using StateMatrix = Eigen::Matrix<double, 12, 12>;

enum class PositionSource { kClas, kRtk };

struct PositionBlock {  // CLAS or RTK: r = W (x_i - z)
  PositionSource source = PositionSource::kClas;
  int antenna = 0;
  Eigen::Vector3d z = Eigen::Vector3d::Zero();  // relative to origin_W
  Eigen::Matrix3d sqrt_info = Eigen::Matrix3d::Identity();
  RobustKernel kernel;
};

struct BaselineBlock {  // moving base: r = W (x_rover - x_base - b)
  int pair = 0;         // index into kPairs
  int base = 0;
  int rover = 1;
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sqrt_info = Eigen::Matrix3d::Identity();
  RobustKernel kernel;
};

struct LengthBlock {  // r = (|x_b - x_a| - L) / sigma
  int index = 0;      // 0: pair 1-2, 1: pair 3-4
  int a = 0;
  int b = 1;
  double length_m = 1.0;
  double inv_sigma = 100.0;
  RobustKernel kernel;
};

struct EpochProblem {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  std::array<bool, kNumAntennas> active{};
  std::array<PositionBlock, kNumAntennas> position{};
  int num_position = 0;
  std::array<BaselineBlock, kNumPairs> baseline{};
  int num_baseline = 0;
  std::array<LengthBlock, 2> length{};
  int num_length = 0;
};

// Squared whitened norm of each block at x, in the order position, baseline, length.
struct BlockNorms {
  std::array<double, kNumAntennas> position{};
  std::array<double, kNumPairs> baseline{};
  std::array<double, 2> length{};
};

double Cost(const EpochProblem& problem, const StateVector& x);
BlockNorms SquaredNorms(const EpochProblem& problem, const StateVector& x);

// Gradient g of the cost and two Hessians at x: h_newton with the kernel's exact curvature
// (negative curvature of redescending kernels clamped to zero, so it stays positive
// semi-definite; exact for Huber), and h_weighted = sum rho' J^T J (the IRLS / Gauss-Newton
// information, also the one the covariance is taken from). Either Hessian may be null. Inactive
// antennas get an identity block and a zero gradient. Returns the cost.
double Linearize(const EpochProblem& problem, const StateVector& x, StateVector* g, StateMatrix* h_newton,
                 StateMatrix* h_weighted);

struct SolveOutcome {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  SolveTermination termination = SolveTermination::kNotRun;
};

// Newton with the exact robust Hessian and an Armijo line search; falls back to the weighted
// (IRLS) Hessian when the exact one is singular (e.g. a lone block in Huber's linear region).
SolveOutcome SolveNewton(const EpochProblem& problem, const EstimatorOptions& options, StateVector* x);
// ceres::Solve with the functors of factors.h, dense normal Cholesky, tight tolerances.
SolveOutcome SolveCeres(const EpochProblem& problem, const EstimatorOptions& options, StateVector* x);
// ceres::TinySolver (Levenberg-Marquardt) on residuals rescaled so that |r~|^2 = rho(|r|^2).
SolveOutcome SolveTiny(const EpochProblem& problem, const EstimatorOptions& options, StateVector* x);

SolveOutcome SolveWith(Solver solver, const EpochProblem& problem, const EstimatorOptions& options, StateVector* x);

}  // namespace adt::est
