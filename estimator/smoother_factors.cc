#include "estimator/smoother_factors.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace adt::est {

using RowJacobian = Eigen::Matrix<double, Eigen::Dynamic, kStateDim, Eigen::RowMajor>;

double GaussMarkovPhi(double dt_sec, double tau_sec) { return std::exp(-dt_sec / tau_sec); }

double GaussMarkovStepSigma(double dt_sec, double tau_sec, double sigma) {
  // 1 - exp(-2 dt / tau) without cancellation at small dt.
  return sigma * std::sqrt(-std::expm1(-2.0 * dt_sec / tau_sec));
}

EpochFactorCost::EpochFactorCost(const Factor& factor, bool with_bias) : factor_(factor), with_bias_(with_bias) {
  set_num_residuals(factor.dim);
  for (int v = 0; v < factor.num_variables; ++v) groups_[num_groups_++] = kPosOffset + 3 * factor.variables[v];
  if (with_bias_) {
    groups_[num_groups_++] = kCommonBiasOffset;
    groups_[num_groups_++] = kAntennaBiasOffset + 3 * factor.variables[0];
  }
}

bool EpochFactorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const SmootherState> s(parameters[0]);
  StateVector x = s.segment<12>(kPosOffset);
  const int a = factor_.variables[0];
  if (with_bias_) x.segment<3>(3 * a) += s.segment<3>(kCommonBiasOffset) + s.segment<3>(kAntennaBiasOffset + 3 * a);
  Eigen::Matrix3d j[kMaxFactorVariables];
  factor_.Evaluate(x, residuals, jacobians != nullptr && jacobians[0] != nullptr ? j : nullptr);
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  Eigen::Map<RowJacobian> out(jacobians[0], factor_.dim, kStateDim);
  out.setZero();
  for (int v = 0; v < factor_.num_variables; ++v) {
    out.block(0, kPosOffset + 3 * factor_.variables[v], factor_.dim, 3) += j[v].topRows(factor_.dim);
  }
  if (with_bias_) {
    out.block(0, kCommonBiasOffset, factor_.dim, 3) = j[0].topRows(factor_.dim);
    out.block(0, kAntennaBiasOffset + 3 * a, factor_.dim, 3) = j[0].topRows(factor_.dim);
  }
  return true;
}

TransitionCost::TransitionCost(double dt_sec, const TransitionSigmas& s) : dt_(dt_sec) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  for (int i = 0; i < kNumAntennas; ++i) {
    const Eigen::Matrix3d q = s.truck_motion ? s.accel_psd_W[i] : Eigen::Matrix3d(s.accel_psd.asDiagonal());
    Mat6 cov;
    cov << q * (dt_ * dt_ * dt_ / 3.0), q * (dt_ * dt_ / 2.0), q * (dt_ * dt_ / 2.0), q * dt_;
    const Mat6 l = cov.llt().matrixL();
    motion_sqrt_info_[i] = l.triangularView<Eigen::Lower>().solve(Mat6::Identity());
    const double angle = s.truck_motion ? s.yaw_rate_radps[i] * dt_ : 0.0;
    Eigen::Matrix3d rz = Eigen::Matrix3d::Identity();
    rz.topLeftCorner<2, 2>() << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    m0_[i].setZero();
    m0_[i].topLeftCorner<3, 3>().setIdentity();
    m0_[i].topRightCorner<3, 3>() = dt_ * Eigen::Matrix3d::Identity();
    m0_[i].bottomRightCorner<3, 3>() = rz;
    info_[i] = motion_sqrt_info_[i].transpose() * motion_sqrt_info_[i];
    m0_info_[i] = m0_[i].transpose() * info_[i];
    m0_info_m0_[i] = m0_info_[i] * m0_[i];
  }
  for (int axis = 0; axis < 3; ++axis) {
    common_phi_(axis) = GaussMarkovPhi(dt_, s.common_tau(axis));
    common_inv_sigma_(axis) = 1.0 / GaussMarkovStepSigma(dt_, s.common_tau(axis), s.common_sigma(axis));
  }
  antenna_phi_ = GaussMarkovPhi(dt_, s.antenna_tau);
  for (int axis = 0; axis < 3; ++axis) {
    const double sigma = s.mean_displacement_sigma_mps(axis);
    if (sigma > 0.0) hold_weight_(axis) = 1.0 / (kNumAntennas * sigma * dt_);
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      antenna_inv_sigma_[i](axis) = 1.0 / GaussMarkovStepSigma(dt_, s.antenna_tau, s.antenna_sigma[i](axis));
    }
  }
  SmootherMatrix h01 = SmootherMatrix::Zero();
  AddNormal(SmootherState::Zero(), SmootherState::Zero(), nullptr, &h01, nullptr, nullptr, nullptr);
  for (int c = 0; c < kStateDim; ++c) {
    for (int r = 0; r < kStateDim; ++r) {
      if (h01(r, c) != 0.0) coupling_.push_back(Entry{r, c, h01(r, c)});
    }
  }
}

namespace {
// The (position, velocity) indices of antenna i in the state.
std::array<int, 6> MotionIndices(int i) {
  return {kPosOffset + 3 * i, kPosOffset + 3 * i + 1, kPosOffset + 3 * i + 2,
          kVelOffset + 3 * i, kVelOffset + 3 * i + 1, kVelOffset + 3 * i + 2};
}
}  // namespace

bool TransitionCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const SmootherState> s0(parameters[0]);
  const Eigen::Map<const SmootherState> s1(parameters[1]);
  Eigen::Map<Eigen::Matrix<double, kTransitionDim, 1>> r(residuals);
  using Jac = Eigen::Matrix<double, kTransitionDim, kStateDim, Eigen::RowMajor>;
  const bool j0 = jacobians != nullptr && jacobians[0] != nullptr;
  const bool j1 = jacobians != nullptr && jacobians[1] != nullptr;
  if (j0) Eigen::Map<Jac>(jacobians[0]).setZero();
  if (j1) Eigen::Map<Jac>(jacobians[1]).setZero();
  // Rows 6 i .. 6 i + 5: antenna i's whitened (position, velocity) error.
  for (int i = 0; i < kNumAntennas; ++i) {
    const std::array<int, 6> idx = MotionIndices(i);
    Eigen::Matrix<double, 6, 1> x0, x1;
    for (int a = 0; a < 6; ++a) {
      x0(a) = s0(idx[a]);
      x1(a) = s1(idx[a]);
    }
    const Eigen::Matrix<double, 6, 6>& w = motion_sqrt_info_[i];
    r.segment<6>(6 * i) = w * (x1 - m0_[i] * x0);
    const Eigen::Matrix<double, 6, 6> w_m0 = w * m0_[i];
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; b < 6; ++b) {
        if (j0) jacobians[0][(6 * i + a) * kStateDim + idx[b]] = -w_m0(a, b);
        if (j1) jacobians[1][(6 * i + a) * kStateDim + idx[b]] = w(a, b);
      }
    }
  }
  const int bias_row = 6 * kNumAntennas;
  for (int axis = 0; axis < 3; ++axis) {
    const int c = kCommonBiasOffset + axis;
    const int row = bias_row + axis;
    r(row) = (s1(c) - common_phi_(axis) * s0(c)) * common_inv_sigma_(axis);
    if (j0) jacobians[0][row * kStateDim + c] = -common_phi_(axis) * common_inv_sigma_(axis);
    if (j1) jacobians[1][row * kStateDim + c] = common_inv_sigma_(axis);
  }
  for (int i = 0; i < kNumAntennas; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const int c = kAntennaBiasOffset + 3 * i + axis;
      const int row = bias_row + 3 + 3 * i + axis;
      const double w = antenna_inv_sigma_[i](axis);
      r(row) = (s1(c) - antenna_phi_ * s0(c)) * w;
      if (j0) jacobians[0][row * kStateDim + c] = -antenna_phi_ * w;
      if (j1) jacobians[1][row * kStateDim + c] = w;
    }
  }
  // The held mean displacement, whitened (zero rows where not held).
  const int hold_row = bias_row + 3 + 3 * kNumAntennas;
  for (int axis = 0; axis < 3; ++axis) {
    const double w = hold_weight_(axis);
    double d = 0.0;
    for (int i = 0; i < kNumAntennas; ++i) d += s1(kPosOffset + 3 * i + axis) - s0(kPosOffset + 3 * i + axis);
    r(hold_row + axis) = w * d;
    for (int i = 0; i < kNumAntennas && w > 0.0; ++i) {
      if (j0) jacobians[0][(hold_row + axis) * kStateDim + kPosOffset + 3 * i + axis] = -w;
      if (j1) jacobians[1][(hold_row + axis) * kStateDim + kPosOffset + 3 * i + axis] = w;
    }
  }
  return true;
}

double TransitionCost::AddNormal(const SmootherState& s0, const SmootherState& s1, SmootherMatrix* h00,
                                 SmootherMatrix* h01, SmootherMatrix* h11, SmootherState* g0, SmootherState* g1) const {
  double cost = 0.0;
  // e = s1 - M0 s0 per antenna, info W = L^T L: h00 += M0^T W M0, h01 -= M0^T W, h11 += W,
  // g0 -= M0^T W e, g1 += W e.
  for (int i = 0; i < kNumAntennas; ++i) {
    const std::array<int, 6> idx = MotionIndices(i);
    Eigen::Matrix<double, 6, 1> x0, x1;
    for (int a = 0; a < 6; ++a) {
      x0(a) = s0(idx[a]);
      x1(a) = s1(idx[a]);
    }
    const Eigen::Matrix<double, 6, 6>& info = info_[i];
    const Eigen::Matrix<double, 6, 6>& m0_info = m0_info_[i];
    const Eigen::Matrix<double, 6, 1> e = x1 - m0_[i] * x0;
    const Eigen::Matrix<double, 6, 1> info_e = info * e;
    cost += 0.5 * e.dot(info_e);
    const Eigen::Matrix<double, 6, 1> m0_info_e = m0_[i].transpose() * info_e;
    const Eigen::Matrix<double, 6, 6>& m0_info_m0 = m0_info_m0_[i];
    for (int a = 0; a < 6; ++a) {
      if (g0 != nullptr) (*g0)(idx[a]) -= m0_info_e(a);
      if (g1 != nullptr) (*g1)(idx[a]) += info_e(a);
      for (int b = 0; b < 6; ++b) {
        if (h00 != nullptr) (*h00)(idx[a], idx[b]) += m0_info_m0(a, b);
        if (h01 != nullptr) (*h01)(idx[a], idx[b]) -= m0_info(a, b);
        if (h11 != nullptr) (*h11)(idx[a], idx[b]) += info(a, b);
      }
    }
  }
  auto scalar = [&](int c, double phi, double w) {
    const double r = (s1(c) - phi * s0(c)) * w;
    cost += 0.5 * r * r;
    if (g0 != nullptr) (*g0)(c) -= phi * w * r;
    if (g1 != nullptr) (*g1)(c) += w * r;
    if (h00 != nullptr) (*h00)(c, c) += phi * phi * w * w;
    if (h01 != nullptr) (*h01)(c, c) -= phi * w * w;
    if (h11 != nullptr) (*h11)(c, c) += w * w;
  };
  for (int axis = 0; axis < 3; ++axis) scalar(kCommonBiasOffset + axis, common_phi_(axis), common_inv_sigma_(axis));
  for (int i = 0; i < kNumAntennas; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      scalar(kAntennaBiasOffset + 3 * i + axis, antenna_phi_, antenna_inv_sigma_[i](axis));
    }
  }
  // Held mean displacement: r = w sum_i (p1_i - p0_i) per axis, J1 = w [I I I I], J0 = -J1.
  for (int axis = 0; axis < 3; ++axis) {
    const double w = hold_weight_(axis);
    if (!(w > 0.0)) continue;
    const double w2 = w * w;
    double d = 0.0;
    for (int i = 0; i < kNumAntennas; ++i) d += s1(kPosOffset + 3 * i + axis) - s0(kPosOffset + 3 * i + axis);
    const double r = w * d;
    cost += 0.5 * r * r;
    for (int i = 0; i < kNumAntennas; ++i) {
      const int ci = kPosOffset + 3 * i + axis;
      if (g0 != nullptr) (*g0)(ci) -= w * r;
      if (g1 != nullptr) (*g1)(ci) += w * r;
      for (int j = 0; j < kNumAntennas; ++j) {
        const int cj = kPosOffset + 3 * j + axis;
        if (h00 != nullptr) (*h00)(ci, cj) += w2;
        if (h01 != nullptr) (*h01)(ci, cj) -= w2;
        if (h11 != nullptr) (*h11)(ci, cj) += w2;
      }
    }
  }
  return cost;
}

StatePriorCost::StatePriorCost(double velocity_sigma_mps, const TransitionSigmas& s)
    : inv_velocity_sigma_(1.0 / velocity_sigma_mps) {
  inv_bias_sigma_.head<3>() = s.common_sigma.cwiseInverse();
  for (int i = 0; i < kNumAntennas; ++i) inv_bias_sigma_.segment<3>(3 + 3 * i) = s.antenna_sigma[i].cwiseInverse();
}

bool StatePriorCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const SmootherState> s(parameters[0]);
  Eigen::Map<Eigen::Matrix<double, kStatePriorDim, 1>> r(residuals);
  r.head<12>() = inv_velocity_sigma_ * s.segment<12>(kVelOffset);
  r.tail<15>() = inv_bias_sigma_.cwiseProduct(s.segment<15>(kCommonBiasOffset));
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, kStatePriorDim, kStateDim, Eigen::RowMajor>> j(jacobians[0]);
    j.setZero();
    for (int k = 0; k < 12; ++k) j(k, kVelOffset + k) = inv_velocity_sigma_;
    for (int k = 0; k < 15; ++k) j(12 + k, kCommonBiasOffset + k) = inv_bias_sigma_(k);
  }
  return true;
}

AxleKinematics::AxleKinematics(const adt::AntennaLayout& layout, bool rear, const Eigen::Vector2d& p_JP_S)
    : a_(rear ? 2 : 0) {
  const int b = a_ + 1;
  const Eigen::Vector2d d = (layout.p_JA(b) - layout.p_JA(a_)).head<2>();
  pair_azimuth_S_rad_ = std::atan2(d.y(), d.x());
  r_aP_S_ = p_JP_S - layout.p_JA(a_).head<2>();
}

NonholonomicCost::NonholonomicCost(const adt::AntennaLayout& layout, bool rear, const Eigen::Vector2d& p_JP_S,
                                   double sigma_mps, std::shared_ptr<const AxleSlip> slip,
                                   std::shared_ptr<const AxleCrab> crab)
    : kinematics_(layout, rear, p_JP_S), slip_(std::move(slip)), crab_(std::move(crab)), inv_sigma_(1.0 / sigma_mps) {
  const int a = kinematics_.antenna_a(), b = a + 1;
  groups_ = {kPosOffset + 3 * a, kPosOffset + 3 * b, kVelOffset + 3 * a, kVelOffset + 3 * b};
}

template <class T>
T NonholonomicCost::Residual(const T* xa, const T* xb, const T* va, const T* vb) const {
  T u, lateral, omega;
  kinematics_.Evaluate(xa, xb, va, vb, &u, &lateral, &omega);
  const double k = slip_ ? slip_->gain_s2pm : 0.0;
  if (!crab_) return (lateral - T(k) * u * u * omega) * T(inv_sigma_);
  return (lateral - T(k) * u * u * omega - T(CrabOf(*crab_, k))) * T(inv_sigma_ / crab_->sigma_scale);
}

bool NonholonomicCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double* s = parameters[0];
  if (jacobians == nullptr || jacobians[0] == nullptr) {
    residuals[0] = Residual(s + groups_[0], s + groups_[1], s + groups_[2], s + groups_[3]);
    return true;
  }
  using Jet = ceres::Jet<double, 8>;
  Jet in[4][2];
  for (int g = 0; g < 4; ++g) {
    for (int c = 0; c < 2; ++c) in[g][c] = Jet(s[groups_[g] + c], 2 * g + c);
  }
  const Jet r = Residual(in[0], in[1], in[2], in[3]);
  residuals[0] = r.a;
  Eigen::Map<Eigen::Matrix<double, 1, kStateDim>> j(jacobians[0]);
  j.setZero();
  for (int g = 0; g < 4; ++g) {
    for (int c = 0; c < 2; ++c) j(groups_[g] + c) = r.v(2 * g + c);
  }
  return true;
}

}  // namespace adt::est
