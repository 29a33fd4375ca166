#include "estimator/smoother_chain.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace adt::est {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// S^-1 of an SPD S from its Cholesky factor L: T = L^-1 (lower triangular, by forward
// substitution on T's columns) and S^-1 = T^T T (lower half by dots of T's columns, mirrored).
// n^3 / 3 multiply-adds after the factorisation where solving L L^T X = I takes n^3 and
// ignores the triangles: every epoch of every iteration inverts one S_k, most of a step's time.
bool InvertSpd(const SmootherMatrix& s, SmootherMatrix* inv) {
  constexpr int n = kStateDim;
  const Eigen::LLT<SmootherMatrix> llt(s);
  if (llt.info() != Eigen::Success) return false;
  const SmootherMatrix& l = llt.matrixLLT();  // L in the lower triangle
  const auto d = l.diagonal();
  if (!(d.minCoeff() > 1e-12 * d.maxCoeff())) return false;
  SmootherMatrix t;  // L^-1; only the lower triangle is written and read
  for (int j = 0; j < n; ++j) {
    t(j, j) = 1.0;
    for (int k = j; k < n; ++k) {
      const double y = t(k, j) / l(k, k);
      t(k, j) = y;
      if (k + 1 < n) {
        if (k == j) {
          t.col(j).segment(k + 1, n - k - 1) = -y * l.col(k).segment(k + 1, n - k - 1);
        } else {
          t.col(j).segment(k + 1, n - k - 1) -= y * l.col(k).segment(k + 1, n - k - 1);
        }
      }
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      const double v = t.col(i).segment(i, n - i).dot(t.col(j).segment(i, n - i));
      (*inv)(i, j) = v;
      (*inv)(j, i) = v;
    }
  }
  return true;
}

// 0.5 rho(|r|^2) of one factor on the epoch's state (a measurement or a motion factor: a cost
// with num_groups() 3-column groups); with a, g: its normal-equation blocks.
template <class Cost>
double AddFactor(const Cost& c, const RobustKernel& kernel, const SmootherState& s, bool exact, SmootherMatrix* a,
                 SmootherState* g) {
  constexpr int kMaxGroups = 4;
  const int dim = c.num_residuals();
  double r[kMaxFactorDim];
  double jac[kMaxFactorDim * kStateDim];
  const double* params[1] = {s.data()};
  double* jacs[1] = {jac};
  c.Evaluate(params, r, a != nullptr ? jacs : nullptr);
  double sq = 0.0;
  for (int i = 0; i < dim; ++i) sq += r[i] * r[i];
  double rho[3];
  kernel.Evaluate(sq, rho);
  if (a == nullptr) return 0.5 * rho[0];
  const double w = rho[1];
  const double curv = exact && sq > 0.0 ? std::max(2.0 * rho[2] * sq, -rho[1]) / sq : 0.0;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kStateDim, Eigen::RowMajor>> j(jac, dim, kStateDim);
  const Eigen::Map<const Eigen::VectorXd> rv(r, dim);
  Eigen::Vector3d jr[kMaxGroups];
  for (int p = 0; p < c.num_groups(); ++p) {
    jr[p] = j.middleCols<3>(c.group(p)).transpose() * rv;
    g->segment<3>(c.group(p)) += w * jr[p];
  }
  for (int p = 0; p < c.num_groups(); ++p) {
    for (int q = 0; q < c.num_groups(); ++q) {
      a->block<3, 3>(c.group(p), c.group(q)) +=
          w * (j.middleCols<3>(c.group(p)).transpose() * j.middleCols<3>(c.group(q))) + curv * jr[p] * jr[q].transpose();
    }
  }
  return 0.5 * rho[0];
}

double AddPrior(const StatePriorCost& c, const SmootherState& s, SmootherMatrix* a, SmootherState* g) {
  Eigen::Matrix<double, kStatePriorDim, 1> r;
  Eigen::Matrix<double, kStatePriorDim, kStateDim, Eigen::RowMajor> j;
  const double* params[1] = {s.data()};
  double* jacs[1] = {j.data()};
  c.Evaluate(params, r.data(), a != nullptr ? jacs : nullptr);
  if (a != nullptr) {
    a->noalias() += j.transpose() * j;
    g->noalias() += j.transpose() * r;
  }
  return 0.5 * r.squaredNorm();
}

// G = S^-1 B and B^T G for the sparse coupling B of a transition.
void SparseRight(const SmootherMatrix& s_inv, const TransitionCost& t, SmootherMatrix* g) {
  g->setZero();
  for (const auto& e : t.coupling()) g->col(e.col) += e.value * s_inv.col(e.row);
}
void SparseLeftTransposed(const TransitionCost& t, const SmootherMatrix& g, SmootherMatrix* out) {
  out->setZero();
  for (const auto& e : t.coupling()) out->row(e.col) += e.value * g.row(e.row);
}
SmootherState SparseTimes(const TransitionCost& t, const SmootherState& x) {  // B x
  SmootherState y = SmootherState::Zero();
  for (const auto& e : t.coupling()) y(e.row) += e.value * x(e.col);
  return y;
}
SmootherState SparseTransposedTimes(const TransitionCost& t, const SmootherState& x) {  // B^T x
  SmootherState y = SmootherState::Zero();
  for (const auto& e : t.coupling()) y(e.col) += e.value * x(e.row);
  return y;
}

}  // namespace

void SmootherChain::PushEpoch(double t_sec, const SmootherState& x) {
  ChainEpoch e;
  e.t_sec = t_sec;
  e.x = x;
  epochs_.push_back(std::move(e));
}

double SmootherChain::AddUnaryNormal(int k, bool exact, SmootherMatrix* a, SmootherState* g) const {
  const ChainEpoch& e = epochs_[k];
  double cost = 0.0;
  if (k == 0 && prior_.active) {
    const SmootherState d = e.x - prior_.x_lin;
    const SmootherState hd = prior_.h * d;
    cost += 0.5 * d.dot(hd) + prior_.g.dot(d);
    if (a != nullptr) {
      *a += prior_.h;
      *g += hd + prior_.g;
    }
  }
  for (const ChainUnary& u : e.unary) {
    cost += u.measurement ? AddFactor(*u.measurement, u.kernel, e.x, exact, a, g)
            : u.motion    ? AddFactor(*u.motion, u.kernel, e.x, exact, a, g)
                          : AddPrior(*u.prior, e.x, a, g);
  }
  return cost;
}

double SmootherChain::Cost() const {
  double cost = 0.0;
  for (int k = 0; k < size(); ++k) {
    cost += AddUnaryNormal(k, false, nullptr, nullptr);
    if (k + 1 < size() && epochs_[k].to_next) {
      cost += epochs_[k].to_next->AddNormal(epochs_[k].x, epochs_[k + 1].x, nullptr, nullptr, nullptr, nullptr, nullptr);
    }
  }
  return cost;
}

double SmootherChain::Forward(bool exact, std::vector<SmootherMatrix>* s_inv, std::vector<SmootherState>* u) const {
  const int n = size();
  s_inv->resize(n);
  u->resize(n);
  SmootherMatrix a, gk;
  SmootherState g;
  double cost = 0.0;
  for (int k = 0; k < n; ++k) {
    a.setZero();
    g.setZero();
    const TransitionCost* t_prev = k > 0 ? epochs_[k - 1].to_next.get() : nullptr;
    // The incoming transition's (k, k) blocks (its cost was counted at k - 1): they touch a few
    // blocks, where carrying a full matrix from k - 1 copied and cleared all of it.
    if (t_prev != nullptr) t_prev->AddNormal(epochs_[k - 1].x, epochs_[k].x, nullptr, nullptr, &a, nullptr, &g);
    cost += AddUnaryNormal(k, exact, &a, &g);
    const TransitionCost* t = k + 1 < n ? epochs_[k].to_next.get() : nullptr;
    if (t != nullptr) cost += t->AddNormal(epochs_[k].x, epochs_[k + 1].x, &a, nullptr, nullptr, &g, nullptr);
    if (t_prev != nullptr) {
      // S_k = A_k - B^T S_(k-1)^-1 B, y_k = g_k - B^T u_(k-1), B the (k-1, k) coupling.
      SparseRight((*s_inv)[k - 1], *t_prev, &gk);
      for (const auto& e : t_prev->coupling()) a.row(e.col) -= e.value * gk.row(e.row);  // a -= B^T gk
      g -= SparseTransposedTimes(*t_prev, (*u)[k - 1]);
    }
    if (!InvertSpd(a, &(*s_inv)[k])) return kNaN;
    (*u)[k].noalias() = (*s_inv)[k] * g;
  }
  return cost;
}

ChainSolveReport SmootherChain::Solve(int max_iterations, double step_tolerance, bool exact,
                                     SmootherMatrix* newest_info_inverse, bool line_search) {
  ChainSolveReport report;
  const int n = size();
  if (n == 0) return report;
  // Scratch kept between calls: the fixed lag solves a window of the same size every epoch.
  std::vector<SmootherMatrix>& s_inv = scratch_s_inv_;
  std::vector<SmootherState>& u = scratch_u_;
  std::vector<SmootherState>& delta = scratch_delta_;
  std::vector<SmootherState>& saved = scratch_saved_;
  delta.resize(n);
  saved.resize(n);
  for (int it = 0; it < max_iterations; ++it) {
    const double cost = Forward(exact, &s_inv, &u);
    if (!std::isfinite(cost)) {
      report.failed = true;
      break;
    }
    if (it == 0) report.initial_cost = report.final_cost = cost;
    // Back substitution: delta_k = u_k - S_k^-1 B_k delta_(k+1); the step is -delta.
    delta[n - 1] = u[n - 1];
    for (int k = n - 2; k >= 0; --k) {
      delta[k] = epochs_[k].to_next ? SmootherState(u[k] - s_inv[k] * SparseTimes(*epochs_[k].to_next, delta[k + 1]))
                                    : u[k];
    }
    if (newest_info_inverse != nullptr) *newest_info_inverse = s_inv[n - 1];
    double largest = 0.0;
    for (int k = 0; k < n; ++k) {
      largest = std::max(largest, delta[k].cwiseAbs().maxCoeff());
      saved[k] = epochs_[k].x;
    }
    if (!line_search) {  // warm-started fixed lag: the full step (its cost is the next pass's)
      for (int k = 0; k < n; ++k) epochs_[k].x -= delta[k];
      report.iterations = it + 1;
      report.last_step = largest;
      if (largest < step_tolerance) {
        report.converged = true;
        break;
      }
      continue;
    }
    // Backtracking: the robust and length terms make the cost non-quadratic.
    double step = 1.0, new_cost = cost;
    for (int tries = 0; tries < 6; ++tries) {
      for (int k = 0; k < n; ++k) epochs_[k].x = saved[k] - step * delta[k];
      new_cost = Cost();
      if (new_cost <= cost + 1e-12 * std::abs(cost)) break;
      step *= 0.5;
    }
    if (!(new_cost <= cost + 1e-12 * std::abs(cost))) {
      // No descent along the step (rounding at the optimum, or a bad model): stop here; it
      // counts as converged only if the step was already below the tolerance.
      for (int k = 0; k < n; ++k) epochs_[k].x = saved[k];
      report.iterations = it + 1;
      report.final_cost = cost;
      report.converged = largest < step_tolerance;
      break;
    }
    report.iterations = it + 1;
    report.final_cost = new_cost;
    report.last_step = step * largest;
    if (step * largest < step_tolerance) {
      report.converged = true;
      break;
    }
  }
  return report;
}

bool SmootherChain::PositionMarginals(std::vector<PositionCovariance>* cov) const {
  const int n = size();
  // Solve's buffers (one set of S_k^-1 in memory at a time), released afterwards: this is the
  // batch's last pass, and N of them are 12 KB each.
  std::vector<SmootherMatrix> s_inv = std::move(scratch_s_inv_);
  std::vector<SmootherState> u = std::move(scratch_u_);
  scratch_s_inv_ = {};
  scratch_u_ = {};
  cov->assign(n, PositionCovariance::Constant(kNaN));
  if (n == 0) return true;
  if (!std::isfinite(Forward(false, &s_inv, &u))) return false;
  SmootherMatrix sigma = s_inv[n - 1], gk;
  (*cov)[n - 1] = sigma.topLeftCorner<12, 12>();
  for (int k = n - 2; k >= 0; --k) {
    if (epochs_[k].to_next) {
      SparseRight(s_inv[k], *epochs_[k].to_next, &gk);
    } else {
      gk.setZero();
    }
    sigma = s_inv[k] + gk * sigma * gk.transpose();
    (*cov)[k] = sigma.topLeftCorner<12, 12>();
  }
  return true;
}

bool SmootherChain::NewestMarginal(SmootherMatrix* cov) const {
  std::vector<SmootherMatrix> s_inv;
  std::vector<SmootherState> u;
  if (size() == 0 || !std::isfinite(Forward(false, &s_inv, &u))) return false;
  *cov = s_inv.back();
  return true;
}

bool SmootherChain::MarginalizeFront() {
  if (size() < 2) return false;
  // The coupling H_01 of the transition is constant and sparse (TransitionCost::coupling):
  // H_10 H_00^-1 H_01 by the sparse products, as in Forward.
  SmootherMatrix a00 = SmootherMatrix::Zero(), a11 = SmootherMatrix::Zero();
  SmootherState g0 = SmootherState::Zero(), g1 = SmootherState::Zero();
  AddUnaryNormal(0, false, &a00, &g0);
  const TransitionCost* t = epochs_[0].to_next.get();
  if (t != nullptr) t->AddNormal(epochs_[0].x, epochs_[1].x, &a00, nullptr, &a11, &g0, &g1);
  SmootherMatrix inv;
  if (!InvertSpd(a00, &inv)) return false;
  GaussianPrior p;
  p.active = true;
  p.h = a11;
  p.g = g1;
  if (t != nullptr) {
    SmootherMatrix g, btg;
    SparseRight(inv, *t, &g);
    SparseLeftTransposed(*t, g, &btg);
    p.h -= btg;
    p.h = 0.5 * (p.h + p.h.transpose()).eval();
    p.g -= SparseTransposedTimes(*t, SmootherState(inv * g0));
  }
  p.x_lin = epochs_[1].x;
  epochs_.pop_front();
  prior_ = p;
  return true;
}

}  // namespace adt::est
