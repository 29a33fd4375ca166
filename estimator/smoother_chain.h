// A chain of smoother states (one 39-block per epoch, smoother_factors.h) with unary factors per
// epoch, one transition factor between consecutive epochs and an optional Gaussian prior on the
// oldest state (what marginalisation leaves). The normal matrix of such a chain is block
// tridiagonal, so one Gauss-Newton step is a forward elimination and a back substitution over the
// epochs, O(N 39^3), and the marginal covariance of every state follows from the same
// factorisation by the backward recursion Sigma_k = S_k^-1 + G_k Sigma_(k+1) G_k^T,
// G_k = S_k^-1 B_k (S_k: the forward Schur complements, B_k: the coupling of k and k+1). The
// newest state's marginal is S_N^-1 itself.
//
// Robust kernels: the cost is 0.5 sum rho(|r|^2). Steps use the kernel's exact Hessian
// (rho' J^T J + the curvature along r, clamped >= 0, as the per-epoch Newton solver does);
// covariances and marginalisation use the rho'-weighted information, as the per-epoch
// covariance does.
//
// Marginalising the oldest state x_0 (MarginalizeFront) replaces every factor on it by the
// Gaussian prior on x_1 given by the Schur complement of its linearisation at the current
// estimate: H_p = H_11 - H_10 H_00^-1 H_01, g_p = g_1 - H_10 H_00^-1 g_0. For a linear problem the
// chain after marginalisation has exactly the full problem's solution and marginals.
//
// Usage:
//   SmootherChain chain;
//   chain.PushEpoch(t, x_guess);  chain.AddUnary(k, cost, kernel);  chain.SetTransition(k, cost);
//   chain.Solve(20, 1e-9, /*exact=*/true);
//   std::vector<Eigen::Matrix<double, 12, 12>> cov;  chain.PositionMarginals(&cov);
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "estimator/robust_kernel.h"
#include "estimator/smoother_factors.h"

namespace adt::est {

struct ChainUnary {
  std::shared_ptr<const EpochFactorCost> measurement;  // one of the three is set
  std::shared_ptr<const StatePriorCost> prior;
  RobustKernel kernel;
  std::shared_ptr<const NonholonomicCost> motion;
};

struct ChainEpoch {
  double t_sec = 0.0;
  SmootherState x = SmootherState::Zero();
  std::vector<ChainUnary> unary;
  std::shared_ptr<const TransitionCost> to_next;  // set for every epoch but the newest
};

struct GaussianPrior {
  bool active = false;
  SmootherMatrix h = SmootherMatrix::Zero();
  SmootherState g = SmootherState::Zero();
  SmootherState x_lin = SmootherState::Zero();
};

struct ChainSolveReport {
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double last_step = 0.0;  // largest |dx| of the last step
  bool converged = false;
  bool failed = false;     // a Schur complement was not positive definite
};

using PositionCovariance = Eigen::Matrix<double, 12, 12>;

class SmootherChain {
 public:
  void PushEpoch(double t_sec, const SmootherState& x);
  void AddUnary(int k, ChainUnary unary) { epochs_[k].unary.push_back(std::move(unary)); }
  void SetTransition(int k, std::shared_ptr<const TransitionCost> cost) { epochs_[k].to_next = std::move(cost); }
  int size() const { return static_cast<int>(epochs_.size()); }
  ChainEpoch& epoch(int k) { return epochs_[k]; }
  const ChainEpoch& epoch(int k) const { return epochs_[k]; }
  const GaussianPrior& prior() const { return prior_; }

  double Cost() const;
  // Gauss-Newton (exact robust Hessian if `exact`, else rho'-weighted) with a backtracking line
  // search, until the largest update is below step_tolerance or max_iterations. With
  // `newest_info_inverse`: S_N^-1 of the last iteration's linearisation (for !exact, the
  // newest state's marginal covariance there, saving NewestMarginal's pass).
  // Without `line_search` every step is taken in full (a warm-started fixed lag; saves the
  // cost evaluations; final_cost is then the cost before the last step).
  ChainSolveReport Solve(int max_iterations, double step_tolerance, bool exact,
                         SmootherMatrix* newest_info_inverse = nullptr, bool line_search = true);
  // Marginal covariance of each epoch's antenna positions (rho'-weighted information at the
  // current estimate). False if the information is singular.
  bool PositionMarginals(std::vector<PositionCovariance>* cov) const;
  // Marginal covariance of the newest state (cheaper: one forward pass).
  bool NewestMarginal(SmootherMatrix* cov) const;
  // Replaces the factors of the oldest epoch by a Gaussian prior on the next one, drops it.
  bool MarginalizeFront();

 private:
  // Forward elimination. Fills s_inv[k] (S_k^-1) and u[k] (S_k^-1 y_k); returns the cost, or
  // NaN if some S_k is not positive definite.
  double Forward(bool exact, std::vector<SmootherMatrix>* s_inv, std::vector<SmootherState>* u) const;
  // The normal-equation blocks of epoch k's own factors (prior if k == 0, unary) added to a, g.
  double AddUnaryNormal(int k, bool exact, SmootherMatrix* a, SmootherState* g) const;

  std::deque<ChainEpoch> epochs_;
  GaussianPrior prior_;
  // Solve's per-epoch buffers, reused (PositionMarginals takes and frees the first two).
  mutable std::vector<SmootherMatrix> scratch_s_inv_;
  mutable std::vector<SmootherState> scratch_u_;
  std::vector<SmootherState> scratch_delta_, scratch_saved_;
};

}  // namespace adt::est
