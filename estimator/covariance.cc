#include "estimator/covariance.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace adt::est {

void SetPositionErrorModel(int source, double shared, Factor* f, double error_scale) {
  f->error_scale = error_scale;
  f->source = {source, -1};
  f->source_coef = {std::sqrt(shared), 0.0};
}

void SetBaselineErrorModel(double antenna_fraction, Factor* f) {
  // b = x_rover - x_base: the rover's error enters with +, the base's with -, each carrying half
  // of the antenna part of the pair's variance.
  const double c = std::sqrt(0.5 * antenna_fraction);
  f->error_scale = 1.0;
  f->source = {kSourceAntenna0 + f->variables[0], kSourceAntenna0 + f->variables[1]};
  f->source_coef = {-c, c};
}

void SetExactPrior(Factor* f) {
  f->error_scale = 0.0;
  f->source = {-1, -1};
  f->source_coef = {0.0, 0.0};
}

bool EstimateCovariance(const EpochProblem& p, const StateVector& x, StateMatrix* cov) {
  // Block-sparse: a factor touches at most two antennas, so its A_f = w J^T has at most two
  // non-zero 3x3 blocks; only the source sums v_s are full 12x3.
  using Block = Eigen::Matrix<double, 12, 3>;
  StateMatrix h = StateMatrix::Zero();
  StateMatrix m = StateMatrix::Zero();
  Block v[kNumErrorSources];
  bool used[kNumErrorSources] = {};
  double r[kMaxFactorDim];
  Eigen::Matrix3d j[kMaxFactorVariables];
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    f.Evaluate(x, r, j);
    double s = 0.0;
    for (int d = 0; d < f.dim; ++d) s += r[d] * r[d];
    double rho[3];
    f.kernel.Evaluate(s, rho);
    const double w = rho[1];
    if (!(w > 0.0)) continue;  // a redescending kernel far out: no information, no error either
    const int nv = f.num_variables;
    Eigen::Matrix3d a[kMaxFactorVariables];  // blocks of A_f = w J^T (rows beyond dim are zero)
    for (int q = 0; q < nv; ++q) a[q] = w * j[q].transpose();
    const double e = f.error_scale;
    double own = 1.0;
    for (int q = 0; q < 2; ++q) own -= f.source[q] >= 0 ? f.source_coef[q] * f.source_coef[q] : 0.0;
    for (int u = 0; u < nv; ++u) {
      for (int t = 0; t < nv; ++t) {
        const int iu = 3 * f.variables[u], it = 3 * f.variables[t];
        h.block<3, 3>(iu, it) += a[u] * j[t];
        if (own > 0.0 && e > 0.0) m.block<3, 3>(iu, it) += (own * e * e) * (a[u] * a[t].transpose());
      }
    }
    for (int q = 0; q < 2; ++q) {
      const int src = f.source[q];
      if (src < 0) continue;
      if (!used[src]) v[src].setZero();
      used[src] = true;
      for (int u = 0; u < nv; ++u) v[src].block<3, 3>(3 * f.variables[u], 0) += (f.source_coef[q] * e) * a[u];
    }
  }
  for (int q = 0; q < kNumErrorSources; ++q) {
    if (used[q]) m += v[q] * v[q].transpose();
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    if (!p.active[i]) h.block<3, 3>(3 * i, 3 * i) = Eigen::Matrix3d::Identity();
  }
  Eigen::LLT<StateMatrix> llt(h);
  if (llt.info() != Eigen::Success) return false;
  const StateMatrix hinv_m = llt.solve(m);  // H^-1 M, then (H^-1 (H^-1 M)^T)^T = H^-1 M H^-1
  *cov = llt.solve(hinv_m.transpose()).transpose();
  for (int i = 0; i < kNumAntennas; ++i) {
    if (!p.active[i]) cov->block<3, 3>(3 * i, 3 * i) = Eigen::Matrix3d::Identity();
  }
  return cov->allFinite();
}

}  // namespace adt::est
