// Robust kernels rho(s) of the squared whitened norm s = |r|^2 of one residual block, with the
// threshold k in sigmas (STYLE.md 6). One definition serves every solver: the own Newton solver
// uses rho' and rho'' directly, ceres::Solve sees it through a ceres::LossFunction adapter
// (factors.h) and TinySolver through an exact residual rescaling (solvers.cc).
//
// Convention as in Ceres: the block contributes 0.5 * rho(s) to the cost; rho(0) = 0, rho'(0) = 1.
//
// Usage:
//   RobustKernel huber{RobustLoss::kHuber, 2.8};
//   double rho[3];
//   huber.Evaluate(s, rho);           // rho[0] = rho(s), rho[1] = rho'(s), rho[2] = rho''(s)
//   bool down = huber.IsDownWeighting(s);
#pragma once

#include "estimator/estimator_options.h"

namespace adt::est {

struct RobustKernel {
  RobustLoss loss = RobustLoss::kNone;
  double k_sigmas = 1.0;

  void Evaluate(double s, double rho[3]) const;
  // True when the block is beyond the kernel's threshold (s > k^2), i.e. the kernel gives it less
  // influence than a quadratic would. Always false for kNone.
  bool IsDownWeighting(double s) const { return loss != RobustLoss::kNone && s > k_sigmas * k_sigmas; }
};

}  // namespace adt::est
