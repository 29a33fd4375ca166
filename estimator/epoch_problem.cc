#include "estimator/epoch_problem.h"

#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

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

}  // namespace

int EpochProblem::Find(FactorId id) const {
  for (int k = 0; k < num_factors; ++k) {
    if (factors[k].id == id) return k;
  }
  return -1;
}

bool EpochProblem::HasSectionBaseline() const {
  for (int k = 0; k < num_factors; ++k) {
    const Factor& f = factors[k];
    if (f.id.kind == FactorKind::kMovingBase && AntennaLayout::OnFront(f.variables[0]) == AntennaLayout::OnFront(f.variables[1])) {
      return true;
    }
  }
  return false;
}

bool EpochProblem::DropHingeWithoutSectionBaseline() {
  const int h = Find(FactorId{FactorKind::kHinge, 0});
  if (h < 0 || HasSectionBaseline()) return false;
  for (int k = h + 1; k < num_factors; ++k) factors[k - 1] = factors[k];
  --num_factors;
  return true;
}

FactorNorms SquaredNorms(const EpochProblem& p, const StateVector& x) {
  FactorNorms out{};
  for (int k = 0; k < p.num_factors; ++k) out[k] = p.factors[k].SquaredNorm(x);
  return out;
}

double Cost(const EpochProblem& p, const StateVector& x) {
  double rho[3];
  double cost = 0.0;
  for (int k = 0; k < p.num_factors; ++k) {
    p.factors[k].kernel.Evaluate(p.factors[k].SquaredNorm(x), rho);
    cost += rho[0];
  }
  return 0.5 * cost;
}

double Linearize(const EpochProblem& p, const StateVector& x, StateVector* g, StateMatrix* hn, StateMatrix* hw) {
  g->setZero();
  if (hn != nullptr) hn->setZero();
  if (hw != nullptr) hw->setZero();
  double cost = 0.0;
  double r[kMaxFactorDim];
  Eigen::Matrix3d j[kMaxFactorVariables];
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    f.Evaluate(x, r, j);
    const int nv = f.num_variables;
    // A relative factor's blocks are +-(its rover block) exactly (negation is exact): formed once.
    const bool rel = nv == 2 && f.relative;
    if (f.dim == 3) {
      const Eigen::Map<const Eigen::Vector3d> rv(r);
      const BlockWeights bw = Weigh(f.kernel, rv.squaredNorm());
      cost += bw.rho;
      Eigen::Vector3d wr[kMaxFactorVariables];  // J_v^T r
      if (rel) {
        wr[1] = j[1].transpose() * rv;
        const Eigen::Vector3d gv = bw.w * wr[1];
        g->segment<3>(3 * f.variables[0]) -= gv;
        g->segment<3>(3 * f.variables[1]) += gv;
        const Eigen::Matrix3d a_w = bw.w * (j[1].transpose() * j[1]);
        if (hw != nullptr) AddRelativeBlocks(f, a_w, hw);
        if (hn != nullptr) AddRelativeBlocks(f, a_w + bw.c * (wr[1] * wr[1].transpose()), hn);
        continue;
      }
      for (int v = 0; v < nv; ++v) {
        wr[v] = j[v].transpose() * rv;
        g->segment<3>(3 * f.variables[v]) += bw.w * wr[v];
      }
      for (int u = 0; u < nv; ++u) {
        for (int v = 0; v < nv; ++v) {
          const int iu = 3 * f.variables[u], iv = 3 * f.variables[v];
          const Eigen::Matrix3d a_w = bw.w * (j[u].transpose() * j[v]);
          if (hw != nullptr) hw->block<3, 3>(iu, iv) += a_w;
          if (hn != nullptr) hn->block<3, 3>(iu, iv) += a_w + bw.c * (wr[u] * wr[v].transpose());
        }
      }
    } else {  // 1-D: the weight multiplies the residual first
      const BlockWeights bw = Weigh(f.kernel, r[0] * r[0]);
      cost += bw.rho;
      Eigen::Vector3d jt[kMaxFactorVariables];  // J_v^T (one row)
      if (rel) {
        jt[1] = j[1].row(0).transpose();
        const Eigen::Vector3d gv = bw.w * r[0] * jt[1];
        g->segment<3>(3 * f.variables[0]) -= gv;
        g->segment<3>(3 * f.variables[1]) += gv;
        const Eigen::Matrix3d jj = jt[1] * jt[1].transpose();
        if (hw != nullptr) AddRelativeBlocks(f, bw.w * jj, hw);
        if (hn != nullptr) AddRelativeBlocks(f, (bw.w + bw.c * r[0] * r[0]) * jj, hn);
        continue;
      }
      for (int v = 0; v < nv; ++v) {
        jt[v] = j[v].row(0).transpose();
        g->segment<3>(3 * f.variables[v]) += bw.w * r[0] * jt[v];
      }
      for (int u = 0; u < nv; ++u) {
        for (int v = 0; v < nv; ++v) {
          const int iu = 3 * f.variables[u], iv = 3 * f.variables[v];
          const Eigen::Matrix3d jj = jt[u] * jt[v].transpose();
          if (hw != nullptr) hw->block<3, 3>(iu, iv) += bw.w * jj;
          if (hn != nullptr) hn->block<3, 3>(iu, iv) += (bw.w + bw.c * r[0] * r[0]) * jj;
        }
      }
    }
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
      if (dx.cwiseAbs().maxCoeff() < options.step_tolerance_m) {
        // The last step: its linearisation would never be used, the cost alone decides.
        const double c = Cost(p, x_full);
        if (c <= cost + 1e-4 * slope) {
          *x = x_full;
          out.final_cost = c;
          out.termination = x->allFinite() ? SolveTermination::kConverged : SolveTermination::kFailed;
          return out;
        }
      } else {
        c_full = Linearize(p, x_full, &g_new, &hn_new, nullptr);
        if (c_full <= cost + 1e-4 * slope) {
          accepted = relinearized = true;
          break;
        }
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
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    std::vector<double*> blocks;
    for (int v = 0; v < f.num_variables; ++v) blocks.push_back(xs + 3 * f.variables[v]);
    problem.AddResidualBlock(new FactorCost(f), loss(f.kernel), blocks);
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

  int NumResiduals() const {
    int m = 0;
    for (int k = 0; k < p->num_factors; ++k) m += p->factors[k].dim;
    return m;
  }

  bool operator()(const double* xs, double* residuals, double* jacobian) const {
    const Eigen::Map<const StateVector> x(xs);
    const int m = NumResiduals();
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 12>> jac(jacobian, m, 12);
    if (jacobian != nullptr) jac.setZero();
    int row = 0;
    double r[kMaxFactorDim];
    Eigen::Matrix3d j[kMaxFactorVariables];
    for (int k = 0; k < p->num_factors; ++k) {
      const Factor& f = p->factors[k];
      const int d = f.dim;
      f.Evaluate(x, r, jacobian != nullptr ? j : nullptr);
      const Eigen::Map<const Eigen::VectorXd> rv(r, d);
      double fs, fp;
      Rescale(f.kernel, rv.squaredNorm(), &fs, &fp);
      Eigen::Map<Eigen::VectorXd>(residuals + row, d) = fs * rv;
      if (jacobian != nullptr) {
        // d(f(s) r)/dx = f J + 2 f'(s) r r^T J
        for (int v = 0; v < f.num_variables; ++v) {
          const auto jv = j[v].topRows(d);
          jac.block(row, 3 * f.variables[v], d, 3) = fs * jv + 2.0 * fp * rv * (rv.transpose() * jv);
        }
      }
      row += d;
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
