#include "estimator/epoch_problem.h"

#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "estimator/factors.h"

namespace adt::est {
namespace {

// Per-block weight matrix in whitened space: rho' I + c r r^T / s with c = 2 rho'' s clamped to
// >= -rho' so the block never contributes negative curvature.
struct BlockWeights {
  double rho = 0.0;
  double w = 1.0;   // rho'
  double c = 0.0;   // extra curvature along r, divided by s
};

BlockWeights Weigh(const RobustKernel& kernel, double s) {
  double rho[3];
  kernel.Evaluate(s, rho);
  BlockWeights out;
  out.rho = rho[0];
  out.w = rho[1];
  out.c = s > 0.0 ? std::max(2.0 * rho[2] * s, -rho[1]) / s : 0.0;
  return out;
}

double LengthNorm(const EpochProblem& p, const LengthBlock& l, const StateVector& x, Eigen::Vector3d* u) {
  const Eigen::Vector3d d = x.segment<3>(3 * l.b) - x.segment<3>(3 * l.a);
  const double n = d.norm();
  if (u != nullptr) *u = n > 1e-12 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
  return (n - l.length_m) * l.inv_sigma;
}

}  // namespace

BlockNorms SquaredNorms(const EpochProblem& p, const StateVector& x) {
  BlockNorms out;
  for (int k = 0; k < p.num_position; ++k) {
    const PositionBlock& b = p.position[k];
    out.position[k] = (b.sqrt_info * (x.segment<3>(3 * b.antenna) - b.z)).squaredNorm();
  }
  for (int k = 0; k < p.num_baseline; ++k) {
    const BaselineBlock& b = p.baseline[k];
    out.baseline[k] = (b.sqrt_info * (x.segment<3>(3 * b.rover) - x.segment<3>(3 * b.base) - b.b)).squaredNorm();
  }
  for (int k = 0; k < p.num_length; ++k) {
    const double r = LengthNorm(p, p.length[k], x, nullptr);
    out.length[k] = r * r;
  }
  return out;
}

double Cost(const EpochProblem& p, const StateVector& x) {
  const BlockNorms n = SquaredNorms(p, x);
  double rho[3];
  double cost = 0.0;
  for (int k = 0; k < p.num_position; ++k) {
    p.position[k].kernel.Evaluate(n.position[k], rho);
    cost += rho[0];
  }
  for (int k = 0; k < p.num_baseline; ++k) {
    p.baseline[k].kernel.Evaluate(n.baseline[k], rho);
    cost += rho[0];
  }
  for (int k = 0; k < p.num_length; ++k) {
    p.length[k].kernel.Evaluate(n.length[k], rho);
    cost += rho[0];
  }
  return 0.5 * cost;
}

double Linearize(const EpochProblem& p, const StateVector& x, StateVector* g, StateMatrix* hn, StateMatrix* hw) {
  g->setZero();
  if (hn != nullptr) hn->setZero();
  if (hw != nullptr) hw->setZero();
  double cost = 0.0;
  for (int k = 0; k < p.num_position; ++k) {
    const PositionBlock& b = p.position[k];
    const int i = 3 * b.antenna;
    const Eigen::Vector3d r = b.sqrt_info * (x.segment<3>(i) - b.z);
    const BlockWeights bw = Weigh(b.kernel, r.squaredNorm());
    cost += bw.rho;
    g->segment<3>(i) += bw.w * (b.sqrt_info.transpose() * r);
    if (hw != nullptr) hw->block<3, 3>(i, i) += bw.w * (b.sqrt_info.transpose() * b.sqrt_info);
    if (hn != nullptr) {
      const Eigen::Vector3d wr = b.sqrt_info.transpose() * r;
      hn->block<3, 3>(i, i) += bw.w * (b.sqrt_info.transpose() * b.sqrt_info) + bw.c * (wr * wr.transpose());
    }
  }
  for (int k = 0; k < p.num_baseline; ++k) {
    const BaselineBlock& b = p.baseline[k];
    const int ib = 3 * b.base;
    const int ir = 3 * b.rover;
    const Eigen::Vector3d r = b.sqrt_info * (x.segment<3>(ir) - x.segment<3>(ib) - b.b);
    const BlockWeights bw = Weigh(b.kernel, r.squaredNorm());
    cost += bw.rho;
    const Eigen::Vector3d gr = bw.w * (b.sqrt_info.transpose() * r);
    g->segment<3>(ir) += gr;
    g->segment<3>(ib) -= gr;
    auto add = [&](StateMatrix* h, const Eigen::Matrix3d& a) {
      h->block<3, 3>(ir, ir) += a;
      h->block<3, 3>(ib, ib) += a;
      h->block<3, 3>(ir, ib) -= a;
      h->block<3, 3>(ib, ir) -= a;
    };
    const Eigen::Matrix3d a_w = bw.w * (b.sqrt_info.transpose() * b.sqrt_info);
    if (hw != nullptr) add(hw, a_w);
    if (hn != nullptr) {
      const Eigen::Vector3d wr = b.sqrt_info.transpose() * r;
      add(hn, a_w + bw.c * (wr * wr.transpose()));
    }
  }
  for (int k = 0; k < p.num_length; ++k) {
    const LengthBlock& l = p.length[k];
    Eigen::Vector3d u;
    const double r = LengthNorm(p, l, x, &u);
    const BlockWeights bw = Weigh(l.kernel, r * r);
    cost += bw.rho;
    const Eigen::Vector3d j = u * l.inv_sigma;  // d r / d x_b; d r / d x_a = -j
    g->segment<3>(3 * l.b) += bw.w * r * j;
    g->segment<3>(3 * l.a) -= bw.w * r * j;
    auto add = [&](StateMatrix* h, double m) {
      const Eigen::Matrix3d a = m * (j * j.transpose());
      h->block<3, 3>(3 * l.b, 3 * l.b) += a;
      h->block<3, 3>(3 * l.a, 3 * l.a) += a;
      h->block<3, 3>(3 * l.b, 3 * l.a) -= a;
      h->block<3, 3>(3 * l.a, 3 * l.b) -= a;
    };
    if (hw != nullptr) add(hw, bw.w);
    if (hn != nullptr) add(hn, bw.w + bw.c * r * r);
  }
  for (int a = 0; a < kNumAntennas; ++a) {
    if (p.active[a]) continue;
    g->segment<3>(3 * a).setZero();
    if (hn != nullptr) hn->block<3, 3>(3 * a, 3 * a) = Eigen::Matrix3d::Identity();
    if (hw != nullptr) hw->block<3, 3>(3 * a, 3 * a) = Eigen::Matrix3d::Identity();
  }
  return 0.5 * cost;
}

namespace {

// Cheap singularity test of a Cholesky factor: the pivot ratio bounds the condition number from
// below, which is enough to catch a Huber block left with no curvature along its residual.
bool WellConditioned(const Eigen::LLT<StateMatrix>& llt) {
  if (llt.info() != Eigen::Success) return false;
  const auto d = llt.matrixLLT().diagonal();
  const double lo = d.minCoeff();
  const double hi = d.maxCoeff();
  return lo > 0.0 && lo * lo > 1e-13 * hi * hi;
}

}  // namespace

SolveOutcome SolveNewton(const EpochProblem& p, const EstimatorOptions& options, StateVector* x) {
  SolveOutcome out;
  StateVector g, g_new;
  StateMatrix hn, hn_new, hw;
  Eigen::LLT<StateMatrix> llt;
  double cost = Linearize(p, *x, &g, &hn, nullptr);
  out.initial_cost = cost;
  out.termination = SolveTermination::kMaxIterations;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (g.cwiseAbs().maxCoeff() < options.gradient_tolerance) {
      out.termination = SolveTermination::kConverged;
      break;
    }
    out.iterations = it + 1;
    // Exact Hessian first; the weighted (IRLS) one when the exact one is singular or its step
    // does not decrease the cost. The full step is tried with a full linearisation, which the
    // next iteration reuses; shorter steps only evaluate the cost.
    bool accepted = false;
    bool relinearized = false;
    double c_full = 0.0;
    StateVector dx = StateVector::Zero();
    for (int attempt = 0; attempt < 2 && !accepted; ++attempt) {
      if (attempt == 0) {
        llt.compute(hn);
      } else {
        Linearize(p, *x, &g, nullptr, &hw);
        llt.compute(hw);
      }
      if (!WellConditioned(llt)) continue;
      dx = -llt.solve(g);
      const double slope = g.dot(dx);
      if (!(slope < 0.0)) continue;
      const StateVector x_full = *x + dx;
      c_full = Linearize(p, x_full, &g_new, &hn_new, nullptr);
      if (c_full <= cost + 1e-4 * slope) {
        accepted = relinearized = true;
        break;
      }
      double alpha = 0.5;
      for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
        if (Cost(p, *x + alpha * dx) <= cost + 1e-4 * alpha * slope) {
          dx *= alpha;
          accepted = true;
          break;
        }
      }
    }
    if (!accepted) {
      // No descent left at working precision: converged if the proposed step was negligible.
      out.termination = dx.cwiseAbs().maxCoeff() < 1e3 * options.step_tolerance_m ? SolveTermination::kConverged
                                                                                   : SolveTermination::kFailed;
      break;
    }
    *x += dx;
    if (relinearized) {
      g = g_new;
      hn = hn_new;
      cost = c_full;
    } else {
      cost = Linearize(p, *x, &g, &hn, nullptr);
    }
    if (dx.cwiseAbs().maxCoeff() < options.step_tolerance_m) {
      out.termination = SolveTermination::kConverged;
      break;
    }
  }
  out.final_cost = cost;
  if (!x->allFinite()) out.termination = SolveTermination::kFailed;
  return out;
}

SolveOutcome SolveCeres(const EpochProblem& p, const EstimatorOptions& options, StateVector* x) {
  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  double* xs = x->data();
  auto loss = [](const RobustKernel& k) -> ceres::LossFunction* {
    return k.loss == RobustLoss::kNone ? nullptr : new KernelLoss(k);
  };
  for (int k = 0; k < p.num_position; ++k) {
    const PositionBlock& b = p.position[k];
    problem.AddResidualBlock(PositionFactor::Create(b.z, b.sqrt_info), loss(b.kernel), xs + 3 * b.antenna);
  }
  for (int k = 0; k < p.num_baseline; ++k) {
    const BaselineBlock& b = p.baseline[k];
    problem.AddResidualBlock(MovingBaseFactor::Create(b.b, b.sqrt_info), loss(b.kernel), xs + 3 * b.base,
                             xs + 3 * b.rover);
  }
  for (int k = 0; k < p.num_length; ++k) {
    const LengthBlock& l = p.length[k];
    problem.AddResidualBlock(BaselineLengthFactor::Create(l.length_m, 1.0 / l.inv_sigma), loss(l.kernel),
                             xs + 3 * l.a, xs + 3 * l.b);
  }
  SolveOutcome out;
  if (problem.NumResidualBlocks() == 0) return out;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // Debian's default would be sparse
  so.minimizer_progress_to_stdout = false;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.termination = summary.termination_type == ceres::CONVERGENCE      ? SolveTermination::kConverged
                    : summary.termination_type == ceres::NO_CONVERGENCE ? SolveTermination::kMaxIterations
                                                                        : SolveTermination::kFailed;
  return out;
}

namespace {

// r~ = f(s) r with f = sqrt(rho(s) / s), so 0.5 |r~|^2 = 0.5 rho(s) exactly; the Jacobian of r~
// is exact too (f J + 2 f'(s) r r^T J), hence TinySolver's stationary points are the robust ones.
void Rescale(const RobustKernel& kernel, double s, double* f, double* fp) {
  double rho[3];
  if (kernel.loss == RobustLoss::kNone) {
    *f = 1.0;
    *fp = 0.0;
    return;
  }
  if (s < 1e-10) {  // series: rho = s + rho''(0) s^2 / 2
    kernel.Evaluate(0.0, rho);
    *f = 1.0 + 0.25 * rho[2] * s;
    *fp = 0.25 * rho[2];
    return;
  }
  kernel.Evaluate(s, rho);
  *f = std::sqrt(rho[0] / s);
  *fp = (rho[1] * s - rho[0]) / (2.0 * s * s * *f);
}

struct TinyFunctor {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 12 };
  const EpochProblem* p;

  int NumResiduals() const { return 3 * p->num_position + 3 * p->num_baseline + p->num_length; }

  bool operator()(const double* xs, double* residuals, double* jacobian) const {
    const Eigen::Map<const StateVector> x(xs);
    const int m = NumResiduals();
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 12>> jac(jacobian, m, 12);
    if (jacobian != nullptr) jac.setZero();
    int row = 0;
    // Writes the rescaled 3-D block with Jacobian sqrt_info on `plus` minus on `minus` (-1: none).
    auto block3 = [&](const Eigen::Vector3d& r, const Eigen::Matrix3d& w, int plus, int minus, const RobustKernel& k) {
      double f, fp;
      Rescale(k, r.squaredNorm(), &f, &fp);
      Eigen::Map<Eigen::Vector3d>(residuals + row) = f * r;
      if (jacobian != nullptr) {
        const Eigen::Matrix3d jr = f * w + 2.0 * fp * r * (r.transpose() * w);
        jac.block<3, 3>(row, 3 * plus) = jr;
        if (minus >= 0) jac.block<3, 3>(row, 3 * minus) = -jr;
      }
      row += 3;
    };
    for (int k = 0; k < p->num_position; ++k) {
      const PositionBlock& b = p->position[k];
      block3(b.sqrt_info * (x.segment<3>(3 * b.antenna) - b.z), b.sqrt_info, b.antenna, -1, b.kernel);
    }
    for (int k = 0; k < p->num_baseline; ++k) {
      const BaselineBlock& b = p->baseline[k];
      block3(b.sqrt_info * (x.segment<3>(3 * b.rover) - x.segment<3>(3 * b.base) - b.b), b.sqrt_info, b.rover,
             b.base, b.kernel);
    }
    for (int k = 0; k < p->num_length; ++k) {
      const LengthBlock& l = p->length[k];
      const Eigen::Vector3d d = x.segment<3>(3 * l.b) - x.segment<3>(3 * l.a);
      const double n = d.norm();
      const double r = (n - l.length_m) * l.inv_sigma;
      double f, fp;
      Rescale(l.kernel, r * r, &f, &fp);
      residuals[row] = f * r;
      if (jacobian != nullptr && n > 1e-12) {
        const Eigen::RowVector3d j = (f + 2.0 * fp * r * r) * l.inv_sigma / n * d.transpose();
        jac.block<1, 3>(row, 3 * l.b) = j;
        jac.block<1, 3>(row, 3 * l.a) = -j;
      }
      row += 1;
    }
    return true;
  }
};

}  // namespace

SolveOutcome SolveTiny(const EpochProblem& p, const EstimatorOptions& options, StateVector* x) {
  SolveOutcome out;
  TinyFunctor functor{&p};
  if (functor.NumResiduals() == 0) return out;
  ceres::TinySolver<TinyFunctor> solver;
  solver.options.max_num_iterations = options.max_iterations;
  solver.options.gradient_tolerance = options.gradient_tolerance;
  solver.options.parameter_tolerance = 1e-14;
  solver.options.function_tolerance = 0.0;
  solver.options.cost_threshold = 0.0;
  const auto& summary = solver.Solve(functor, x);
  out.iterations = summary.iterations;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.termination = summary.status == decltype(solver)::HIT_MAX_ITERATIONS ? SolveTermination::kMaxIterations
                                                                           : SolveTermination::kConverged;
  if (!x->allFinite()) out.termination = SolveTermination::kFailed;
  return out;
}

SolveOutcome SolveWith(Solver solver, const EpochProblem& p, const EstimatorOptions& options, StateVector* x) {
  switch (solver) {
    case Solver::kCeres:
      return SolveCeres(p, options, x);
    case Solver::kTinySolver:
      return SolveTiny(p, options, x);
    case Solver::kGaussNewton:
      break;
  }
  return SolveNewton(p, options, x);
}

}  // namespace adt::est
