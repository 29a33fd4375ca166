// One epoch's least-squares problem in a solver-neutral form, and the three solvers that
// minimise it. EpochEstimator (epoch_estimator.h) assembles it from a GnssEpoch; tests and the
// benchmark call the solvers directly to compare them on identical problems.
//
// Unknowns: the four antenna positions stacked into a 12-vector, relative to origin_W (the mean
// initial guess) so the solvers work on numbers of metres, not of kilometres. Antennas whose
// `active` flag is false are not unknowns of this epoch (no factor determines them): the solvers
// leave their entries unchanged.
//
// The problem is a list of factors (factors.h): each has an id, a dimension, the antennas it
// depends on, one Evaluate of its whitened residual and Jacobian, and a kernel. The Newton
// back-end, TinySolver and Ceres all consume that list; nothing else writes a residual.
//
// Cost = 0.5 * sum over factors of rho(|r|^2), r the whitened residual.
//
// Usage:
//   EpochProblem problem = ...;             // factors added, measurements relative to origin_W
//   StateVector x = initial_guess;          // relative to origin_W
//   SolveOutcome out = SolveNewton(problem, options, &x);
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/types.h"
#include "estimator/estimator_options.h"
#include "estimator/factors.h"

namespace adt::est {

// At most: 4 CLAS, 4 RTK, 6 baselines, 2 lengths, the hinge.
inline constexpr int kMaxFactors = 2 * kNumAntennas + kNumPairs + 2 + 1;

struct EpochProblem {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  std::array<bool, kNumAntennas> active{};
  std::array<Factor, kMaxFactors> factors{};
  int num_factors = 0;

  Factor& Add(const Factor& f) { return factors[num_factors++] = f; }
  // Empty again (the factor slots past num_factors are never read: cheaper than a new problem).
  void Clear() {
    origin_W.setZero();
    active.fill(false);
    num_factors = 0;
  }
  // Index of the factor with `id` in factors, -1 if absent.
  int Find(FactorId id) const;
  // The hinge factor stays only beside a baseline inside a section (1-2 or 3-4), which fixes
  // that section's heading for the joint to carry to the other. Without any baseline the angles
  // are the CLAS-only answer (the fault search's fallback promises it), which the joint would tie
  // to the sections' absolute CLAS errors (refix biases, float errors differ per antenna); with
  // cross baselines only, one wrong fix nothing can refute would move both sections through the
  // joint. HasSectionBaseline is the rule; the drop applies it, true if the hinge was dropped.
  bool HasSectionBaseline() const;
  bool DropHingeWithoutSectionBaseline();
};

// Squared whitened norm |r|^2 of each factor at x, in factor order.
using FactorNorms = std::array<double, kMaxFactors>;

double Cost(const EpochProblem& problem, const StateVector& x);
FactorNorms SquaredNorms(const EpochProblem& problem, const StateVector& x);

// Gradient g of the cost and two Hessians at x: h_newton with the kernel's exact curvature
// (negative curvature of redescending kernels clamped to zero, so it stays positive
// semi-definite; exact for Huber), and h_weighted = sum rho' J^T J (the IRLS / Gauss-Newton
// information). Either Hessian may be null. Inactive antennas get an identity block and a zero
// gradient. Returns the cost.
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
// ceres::Solve with one FactorCost (factors.h) per factor, dense normal Cholesky, tight tolerances.
SolveOutcome SolveCeres(const EpochProblem& problem, const EstimatorOptions& options, StateVector* x);
// ceres::TinySolver (Levenberg-Marquardt) on residuals rescaled so that |r~|^2 = rho(|r|^2).
SolveOutcome SolveTiny(const EpochProblem& problem, const EstimatorOptions& options, StateVector* x);

SolveOutcome SolveWith(Solver solver, const EpochProblem& problem, const EstimatorOptions& options, StateVector* x);

}  // namespace adt::est
