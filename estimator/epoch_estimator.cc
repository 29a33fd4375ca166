#include "estimator/epoch_estimator.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/angles.h"
#include "core/truck_state.h"
#include "estimator/factors.h"

namespace adt::est {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Usable(FixStatus s) { return s == FixStatus::kFloat || s == FixStatus::kFix; }

bool FiniteAndBounded(const Eigen::Vector3d& v, double bound) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= bound;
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
  // The output quantities by their one definition (core/truck_state.h), from the positions
  // relative to the origin (the control point is shifted back below).
  const bool front = est->antenna_valid[0] && est->antenna_valid[1];
  const bool rear = est->antenna_valid[2] && est->antenna_valid[3];
  std::array<Eigen::Vector3d, kNumAntennas> p_A;
  for (int i = 0; i < kNumAntennas; ++i) p_A[i] = x.segment<3>(3 * i);
  const adt::ControlPointRotation rotation = options_.control_point_model == ControlPointModel::kYawPitch
                                                 ? adt::ControlPointRotation::kYawTilt
                                                 : adt::ControlPointRotation::kYaw;
  adt::TruckStateJacobian jac;
  const adt::TruckState state = adt::TruckStateFromAntennas(p_A, layout_, rotation, &jac);
  const bool front_ok = front && state.front_valid;
  const bool rear_ok = rear && state.rear_valid;

  est->heading_valid = front_ok;
  est->heading_rad = front_ok ? state.heading_rad : kNaN;
  est->heading_var_rad2 = front_ok ? (jac.heading * cov * jac.heading.transpose())(0, 0) : kNaN;
  est->antenna_azimuth_12_rad = front_ok ? state.antenna_azimuth_12_rad : kNaN;

  est->articulation_valid = front_ok && rear_ok;
  est->articulation_rad = est->articulation_valid ? state.articulation_rad : kNaN;
  est->articulation_var_rad2 =
      est->articulation_valid ? (jac.articulation * cov * jac.articulation.transpose())(0, 0) : kNaN;
  est->antenna_azimuth_diff_rad = est->articulation_valid ? state.antenna_azimuth_diff_rad : kNaN;

  est->control_point_valid = est->articulation_valid;
  if (est->control_point_valid) {
    est->p_WC_W = state.p_WC_W + p.origin_W;
    est->cov_WC_W = jac.control_point * cov * jac.control_point.transpose();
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
