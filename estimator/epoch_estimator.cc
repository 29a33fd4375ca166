#include "estimator/epoch_estimator.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/angles.h"
#include "estimator/factors.h"

namespace adt::est {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Below this horizontal antenna separation (m) a section's heading is not defined.
constexpr double kMinHorizontalBaselineM = 1e-3;

bool Usable(FixStatus s) { return s == FixStatus::kFloat || s == FixStatus::kFix; }

bool FiniteAndBounded(const Eigen::Vector3d& v, double bound) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= bound;
}

// Elevation of d above the horizontal and its gradient with respect to d.
double Elevation(const Eigen::Vector3d& d, Eigen::Vector3d* grad) {
  const double h = d.head<2>().norm();
  const double n2 = d.squaredNorm();
  if (grad != nullptr) {
    *grad = h > 0.0 ? Eigen::Vector3d(-d.z() * d.x() / (h * n2), -d.z() * d.y() / (h * n2), h / n2)
                    : Eigen::Vector3d::Zero();
  }
  return std::atan2(d.z(), h);
}

// Angle of the horizontal projection of d and its gradient with respect to d.
double Azimuth(const Eigen::Vector3d& d, Eigen::Vector3d* grad) {
  const double h2 = d.x() * d.x() + d.y() * d.y();
  if (grad != nullptr) *grad = h2 > 0.0 ? Eigen::Vector3d(-d.y() / h2, d.x() / h2, 0.0) : Eigen::Vector3d::Zero();
  return std::atan2(d.y(), d.x());
}

}  // namespace

EpochEstimator::EpochEstimator(const MethodOptions& method, const EstimatorOptions& options,
                               const adt::AntennaLayout& layout)
    : method_(method), options_(options), layout_(layout) {
  for (int i = 0; i < kNumAntennas; ++i) p_AJ_S_[i] = -layout_.p_JA(i);
  const Eigen::Vector3d d12 = layout_.p_JA(1) - layout_.p_JA(0);
  const Eigen::Vector3d d34 = layout_.p_JA(3) - layout_.p_JA(2);
  alpha12_rad_ = std::atan2(d12.y(), d12.x());
  alpha34_rad_ = std::atan2(d34.y(), d34.x());
  epsilon12_rad_ = std::atan2(d12.z(), d12.head<2>().norm());
  epsilon34_rad_ = std::atan2(d34.z(), d34.head<2>().norm());
}

bool EpochEstimator::BuildProblem(const adt::GnssEpoch& epoch, EpochProblem* p, StateVector* x0,
                                  adt::StateEstimate* est, const FactorMask* excluded) const {
  *p = EpochProblem();
  const FactorMask none;
  const FactorMask& mask = excluded != nullptr ? *excluded : none;
  est->clas_verdict.fill(FactorVerdict::kAbsent);
  est->rtk_verdict.fill(FactorVerdict::kAbsent);
  est->moving_base_verdict.fill(FactorVerdict::kAbsent);
  est->length_verdict.fill(FactorVerdict::kAbsent);
  const double bound = options_.max_abs_coordinate_m;

  std::array<bool, kNumAntennas> absolute{};
  std::array<bool, kNumAntennas> guessed{};
  std::array<Eigen::Vector3d, kNumAntennas> guess{};
  auto add_absolute = [&](PositionSource which, const std::array<PositionSolution, kNumAntennas>& source,
                          std::array<FactorVerdict, kNumAntennas>& verdicts, RobustLoss loss, double k) {
    const auto& masked = which == PositionSource::kClas ? mask.clas : mask.rtk;
    for (int i = 0; i < kNumAntennas; ++i) {
      const PositionSolution& s = source[i];
      if (!Usable(s.status)) continue;
      Eigen::Matrix3d w;
      if (masked[i] || !FiniteAndBounded(s.p_W, bound) || SqrtInformation(s.cov_W, options_, &w) != CovarianceCheck::kOk) {
        verdicts[i] = FactorVerdict::kRejected;
        continue;
      }
      PositionBlock& b = p->position[p->num_position++];
      b.source = which;
      b.antenna = i;
      b.z = s.p_W;
      b.sqrt_info = w;
      b.kernel = RobustKernel{loss, k};
      verdicts[i] = FactorVerdict::kUsed;
      absolute[i] = true;
      if (!guessed[i]) {
        guess[i] = s.p_W;
        guessed[i] = true;
      }
    }
  };
  if (method_.use_clas) add_absolute(PositionSource::kClas, epoch.clas, est->clas_verdict, method_.clas_loss, method_.clas_loss_sigmas);
  if (method_.use_rtk) add_absolute(PositionSource::kRtk, epoch.rtk, est->rtk_verdict, method_.rtk_loss, method_.rtk_loss_sigmas);

  // Moving-base candidates and the components they join.
  std::array<int, kNumAntennas> component = {0, 1, 2, 3};
  auto find = [&](int a) {
    while (component[a] != a) a = component[a];
    return a;
  };
  std::array<bool, kNumPairs> candidate{};
  std::array<Eigen::Matrix3d, kNumPairs> mb_w{};
  if (method_.use_moving_base) {
    for (int m = 0; m < kNumPairs; ++m) {
      const BaselineSolution& s = epoch.moving_base[m];
      if (s.status != FixStatus::kFix) continue;
      if (mask.moving_base[m] || !FiniteAndBounded(s.b_W, bound) || SqrtInformation(s.cov_W, options_, &mb_w[m]) != CovarianceCheck::kOk) {
        est->moving_base_verdict[m] = FactorVerdict::kRejected;
        continue;
      }
      candidate[m] = true;
      component[find(kPairs[m].base)] = find(kPairs[m].rover);
    }
  }
  std::array<bool, kNumAntennas> component_absolute{};
  for (int i = 0; i < kNumAntennas; ++i) {
    if (absolute[i]) component_absolute[find(i)] = true;
  }
  for (int i = 0; i < kNumAntennas; ++i) p->active[i] = component_absolute[find(i)];
  // Baselines inside an undetermined component have nothing to anchor them: left out (absent).
  for (int m = 0; m < kNumPairs; ++m) {
    if (!candidate[m] || !p->active[kPairs[m].base]) continue;
    BaselineBlock& b = p->baseline[p->num_baseline++];
    b.pair = m;
    b.base = kPairs[m].base;
    b.rover = kPairs[m].rover;
    b.b = epoch.moving_base[m].b_W;
    b.sqrt_info = mb_w[m];
    b.kernel = RobustKernel{method_.moving_base_loss, method_.moving_base_loss_sigmas};
    est->moving_base_verdict[m] = FactorVerdict::kUsed;
  }
  if (method_.use_baseline_length) {
    const double lengths[2] = {layout_.length_12_m(), layout_.length_34_m()};
    for (int k = 0; k < 2; ++k) {
      const int a = 2 * k;
      if (!p->active[a] || !p->active[a + 1]) continue;
      if (mask.length[k]) {
        est->length_verdict[k] = FactorVerdict::kRejected;
        continue;
      }
      LengthBlock& l = p->length[p->num_length++];
      l.index = k;
      l.a = a;
      l.b = a + 1;
      l.length_m = lengths[k];
      l.inv_sigma = 1.0 / options_.baseline_length_sigma_m;
      l.kernel = RobustKernel{method_.baseline_length_loss, method_.baseline_length_loss_sigmas};
      est->length_verdict[k] = FactorVerdict::kUsed;
    }
  }

  // Initial guess: absolute measurement, else carried along fixed baselines, else last epoch.
  bool changed = true;
  while (changed) {
    changed = false;
    for (int k = 0; k < p->num_baseline; ++k) {
      const BaselineBlock& b = p->baseline[k];
      if (guessed[b.base] && !guessed[b.rover]) {
        guess[b.rover] = guess[b.base] + b.b;
        guessed[b.rover] = changed = true;
      } else if (guessed[b.rover] && !guessed[b.base]) {
        guess[b.base] = guess[b.rover] - b.b;
        guessed[b.base] = changed = true;
      }
    }
  }
  int n_active = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumAntennas; ++i) {
    if (!p->active[i]) continue;
    if (!guessed[i] && previous_valid_[i]) {
      guess[i] = previous_p_WA_W_[i];
      guessed[i] = true;
    }
    if (guessed[i]) {
      origin += guess[i];
      ++n_active;
    }
  }
  if (n_active == 0) return false;
  origin /= n_active;
  p->origin_W = origin;
  x0->setZero();
  for (int i = 0; i < kNumAntennas; ++i) {
    if (p->active[i] && guessed[i]) x0->segment<3>(3 * i) = guess[i] - origin;
  }
  for (int k = 0; k < p->num_position; ++k) p->position[k].z -= origin;
  return true;
}

void EpochEstimator::Evaluate(const EpochProblem& p, const StateVector& x, adt::StateEstimate* est) const {
  // Verdicts at the solution: down-weighted when beyond the kernel's threshold.
  const BlockNorms n = SquaredNorms(p, x);
  for (int k = 0; k < p.num_position; ++k) {
    const PositionBlock& b = p.position[k];
    auto& verdicts = b.source == PositionSource::kRtk ? est->rtk_verdict : est->clas_verdict;
    if (b.kernel.IsDownWeighting(n.position[k])) verdicts[b.antenna] = FactorVerdict::kDownWeighted;
  }
  for (int k = 0; k < p.num_baseline; ++k) {
    if (p.baseline[k].kernel.IsDownWeighting(n.baseline[k])) {
      est->moving_base_verdict[p.baseline[k].pair] = FactorVerdict::kDownWeighted;
    }
  }
  for (int k = 0; k < p.num_length; ++k) {
    if (p.length[k].kernel.IsDownWeighting(n.length[k])) est->length_verdict[p.length[k].index] = FactorVerdict::kDownWeighted;
  }

  // Solution covariance from the weighted information.
  StateVector g;
  StateMatrix h;
  Linearize(p, x, &g, nullptr, &h);
  Eigen::LLT<StateMatrix> llt(h);
  StateMatrix cov = StateMatrix::Identity();
  bool cov_ok = llt.info() == Eigen::Success;
  if (cov_ok) {
    cov = llt.solve(StateMatrix::Identity());
    cov_ok = cov.allFinite();
  }

  for (int i = 0; i < kNumAntennas; ++i) {
    est->antenna_valid[i] = p.active[i] && cov_ok;
    est->p_WA_W[i] = est->antenna_valid[i] ? Eigen::Vector3d(x.segment<3>(3 * i) + p.origin_W)
                                           : Eigen::Vector3d::Constant(kNaN);
  }
  const bool front = est->antenna_valid[0] && est->antenna_valid[1];
  const bool rear = est->antenna_valid[2] && est->antenna_valid[3];
  Eigen::Vector3d g12, g34;
  const Eigen::Vector3d d12 = x.segment<3>(3) - x.segment<3>(0);
  const Eigen::Vector3d d34 = x.segment<3>(9) - x.segment<3>(6);
  const double theta12 = Azimuth(d12, &g12);
  const double theta34 = Azimuth(d34, &g34);
  const bool front_ok = front && d12.head<2>().norm() > kMinHorizontalBaselineM;
  const bool rear_ok = rear && d34.head<2>().norm() > kMinHorizontalBaselineM;
  // Gradients of theta12 and theta34 with respect to the 12-vector.
  Eigen::Matrix<double, 1, 12> j12 = Eigen::Matrix<double, 1, 12>::Zero();
  Eigen::Matrix<double, 1, 12> j34 = Eigen::Matrix<double, 1, 12>::Zero();
  j12.segment<3>(0) = -g12.transpose();
  j12.segment<3>(3) = g12.transpose();
  j34.segment<3>(6) = -g34.transpose();
  j34.segment<3>(9) = g34.transpose();

  est->heading_valid = front_ok;
  est->heading_rad = front_ok ? theta12 : kNaN;
  est->heading_var_rad2 = front_ok ? (j12 * cov * j12.transpose())(0, 0) : kNaN;

  est->articulation_valid = front_ok && rear_ok;
  const Eigen::Matrix<double, 1, 12> ja = j12 - j34;
  est->articulation_rad = est->articulation_valid ? WrapToPi(theta12 - theta34 - (alpha12_rad_ - alpha34_rad_)) : kNaN;
  est->articulation_var_rad2 = est->articulation_valid ? (ja * cov * ja.transpose())(0, 0) : kNaN;

  est->control_point_valid = est->articulation_valid;
  if (est->control_point_valid) {
    const double psi[2] = {theta12 - alpha12_rad_, theta34 - alpha34_rad_};
    const bool with_pitch = options_.control_point_model == ControlPointModel::kYawPitch;
    Eigen::Vector3d ge12 = Eigen::Vector3d::Zero(), ge34 = Eigen::Vector3d::Zero();
    const double phi[2] = {with_pitch ? Elevation(d12, &ge12) - epsilon12_rad_ : 0.0,
                           with_pitch ? Elevation(d34, &ge34) - epsilon34_rad_ : 0.0};
    Eigen::Matrix<double, 1, 12> jp[2];  // gradients of the section pitches
    for (auto& j : jp) j.setZero();
    jp[0].segment<3>(0) = -ge12.transpose();
    jp[0].segment<3>(3) = ge12.transpose();
    jp[1].segment<3>(6) = -ge34.transpose();
    jp[1].segment<3>(9) = ge34.transpose();
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 3, 12> jc = Eigen::Matrix<double, 3, 12>::Zero();
    for (int i = 0; i < kNumAntennas; ++i) {
      const int s = i < 2 ? 0 : 1;
      const Eigen::Matrix3d rz = Eigen::AngleAxisd(psi[s], Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Matrix3d ry = Eigen::AngleAxisd(-phi[s], Eigen::Vector3d::UnitY()).toRotationMatrix();
      Eigen::Matrix3d drz, dry;  // derivatives with respect to psi and phi
      drz << -rz(1, 0), -rz(1, 1), 0, rz(0, 0), rz(0, 1), 0, 0, 0, 0;
      dry << ry(0, 2), 0, -ry(0, 0), 0, 0, 0, ry(0, 0), 0, ry(0, 2);
      const Eigen::Vector3d& b = p_AJ_S_[i];
      c += x.segment<3>(3 * i) + rz * (ry * b);
      jc.block<3, 3>(0, 3 * i) += Eigen::Matrix3d::Identity();
      jc += (drz * (ry * b)) * (s == 0 ? j12 : j34);
      if (with_pitch) jc += (rz * (dry * b)) * jp[s];
    }
    est->p_WC_W = 0.25 * c + p.origin_W;
    jc *= 0.25;
    est->cov_WC_W = jc * cov * jc.transpose();
  } else {
    est->p_WC_W = Eigen::Vector3d::Constant(kNaN);
    est->cov_WC_W = Eigen::Matrix3d::Constant(kNaN);
  }
}

bool EpochEstimator::SolveMasked(const adt::GnssEpoch& epoch, const FactorMask& mask, EpochProblem* problem,
                                 StateVector* x, adt::StateEstimate* est) const {
  *est = adt::StateEstimate();
  est->t_sec = epoch.t_sec;
  const bool any = BuildProblem(epoch, problem, x, est, &mask);
  if (any) {
    // Redescending kernels (Cauchy, Geman-McClure, DCS) give blocks far from the initial guess
    // almost no weight: from the CLAS-based guess (cm off) every mm-level baseline starts there
    // and would be ignored. Solve first with Huber at the same threshold, then from there.
    bool redescending = false;
    EpochProblem convex = *problem;
    auto soften = [&](RobustKernel& k) {
      if (k.loss == RobustLoss::kCauchy || k.loss == RobustLoss::kGemanMcClure || k.loss == RobustLoss::kDcs) {
        k.loss = RobustLoss::kHuber;
        redescending = true;
      }
    };
    for (int k = 0; k < convex.num_position; ++k) soften(convex.position[k].kernel);
    for (int k = 0; k < convex.num_baseline; ++k) soften(convex.baseline[k].kernel);
    for (int k = 0; k < convex.num_length; ++k) soften(convex.length[k].kernel);
    if (redescending) SolveWith(options_.solver, convex, options_, x);
    const SolveOutcome out = SolveWith(options_.solver, *problem, options_, x);
    est->report.iterations = out.iterations;
    est->report.initial_cost = out.initial_cost;
    est->report.final_cost = out.final_cost;
    est->report.termination = out.termination;
  }
  if (any && est->report.termination != SolveTermination::kFailed && x->allFinite()) {
    Evaluate(*problem, *x, est);
    return true;
  }
  est->antenna_valid.fill(false);
  for (auto& p : est->p_WA_W) p = Eigen::Vector3d::Constant(kNaN);
  est->heading_rad = est->articulation_rad = est->heading_var_rad2 = est->articulation_var_rad2 = kNaN;
  est->p_WC_W = Eigen::Vector3d::Constant(kNaN);
  est->cov_WC_W = Eigen::Matrix3d::Constant(kNaN);
  return false;
}

void EpochEstimator::RunConsistencyChecks(const adt::GnssEpoch& epoch, FactorMask* mask) {
  BaselineCandidates c;
  for (int m = 0; m < kNumPairs; ++m) {
    const BaselineSolution& s = epoch.moving_base[m];
    Eigen::Matrix3d w;
    c.present[m] = s.status == FixStatus::kFix && !mask->moving_base[m] &&
                   FiniteAndBounded(s.b_W, options_.max_abs_coordinate_m) &&
                   SqrtInformation(s.cov_W, options_, &w) == CovarianceCheck::kOk;
    if (c.present[m]) {
      c.b_W[m] = s.b_W;
      c.cov_W[m] = s.cov_W;
    }
  }
  const BaselineCheck r = CheckBaselines(c, layout_, method_, &baseline_memory_, epoch.t_sec);
  defence_.triangles_tested = r.triangles_tested;
  defence_.triangles_failed = r.triangles_failed;
  for (int m = 0; m < kNumPairs; ++m) {
    if (r.reason[m] == RejectReason::kNone) continue;
    mask->moving_base[m] = true;
    defence_.moving_base[m] = r.reason[m];
  }
}

bool EpochEstimator::GateOnce(const EpochProblem& p, const StateVector& x, FactorMask* mask) {
  const double q3 = ChiSquareUpperQuantile(3, method_.gate_false_alarm);
  const BlockNorms n = SquaredNorms(p, x);
  double worst = 1.0;
  int kind = -1, index = -1;  // kind 0: position block, 1: baseline block
  // A position block is gated only while another one remains (the epoch keeps an anchor).
  for (int k = 0; p.num_position > 1 && k < p.num_position; ++k) {
    if (n.position[k] / q3 > worst) {
      worst = n.position[k] / q3;
      kind = 0;
      index = k;
    }
  }
  for (int k = 0; k < p.num_baseline; ++k) {
    if (n.baseline[k] / q3 > worst) {
      worst = n.baseline[k] / q3;
      kind = 1;
      index = k;
    }
  }
  if (kind < 0) return false;
  if (kind == 0) {
    const PositionBlock& b = p.position[index];
    if (b.source == PositionSource::kClas) {
      mask->clas[b.antenna] = true;
      defence_.clas[b.antenna] = RejectReason::kGate;
    } else {
      mask->rtk[b.antenna] = true;
      defence_.rtk[b.antenna] = RejectReason::kGate;
    }
  } else {
    mask->moving_base[p.baseline[index].pair] = true;
    defence_.moving_base[p.baseline[index].pair] = RejectReason::kGate;
  }
  return true;
}

adt::StateEstimate EpochEstimator::Solve(const adt::GnssEpoch& epoch, const FactorMask* excluded) {
  const auto start = std::chrono::steady_clock::now();
  defence_ = DefenceReport();
  FactorMask mask = excluded != nullptr ? *excluded : FactorMask();
  auto mark_caller = [](const auto& masked, auto& reasons) {
    for (std::size_t i = 0; i < masked.size(); ++i) {
      if (masked[i]) reasons[i] = RejectReason::kCaller;
    }
  };
  mark_caller(mask.clas, defence_.clas);
  mark_caller(mask.rtk, defence_.rtk);
  mark_caller(mask.moving_base, defence_.moving_base);
  const bool checks = method_.use_moving_base && (method_.check_baseline_length || method_.check_loop_closure ||
                                                  method_.check_hinge_radius || method_.check_temporal);
  if (checks) RunConsistencyChecks(epoch, &mask);

  adt::StateEstimate est;
  EpochProblem problem;
  StateVector x;
  bool solved = SolveMasked(epoch, mask, &problem, &x, &est);
  if (method_.chi2_gate) {
    for (int g = 0; solved && g < method_.gate_max_rejections && GateOnce(problem, x, &mask); ++g) {
      solved = SolveMasked(epoch, mask, &problem, &x, &est);
      ++defence_.gate_resolves;
    }
  }
  // Rejections nobody asked for are the bad-data checks of BuildProblem.
  auto mark_bad = [](const auto& verdicts, auto& reasons) {
    for (std::size_t i = 0; i < verdicts.size(); ++i) {
      if (verdicts[i] == FactorVerdict::kRejected && reasons[i] == RejectReason::kNone) reasons[i] = RejectReason::kBadData;
    }
  };
  mark_bad(est.clas_verdict, defence_.clas);
  mark_bad(est.rtk_verdict, defence_.rtk);
  mark_bad(est.moving_base_verdict, defence_.moving_base);

  for (int i = 0; i < kNumAntennas; ++i) {
    if (est.antenna_valid[i]) {
      previous_p_WA_W_[i] = est.p_WA_W[i];
      previous_valid_[i] = true;
    }
  }
  if (method_.check_temporal) {
    for (int m = 0; m < kNumPairs; ++m) {
      const FactorVerdict v = est.moving_base_verdict[m];
      if (v == FactorVerdict::kUsed || v == FactorVerdict::kDownWeighted) {
        baseline_memory_.Accept(m, epoch.moving_base[m].b_W, epoch.t_sec);
      }
    }
  }
  est.report.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return est;
}

}  // namespace adt::est
