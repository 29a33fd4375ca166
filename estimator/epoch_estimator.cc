#include "estimator/epoch_estimator.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/angles.h"
#include "core/truck_state.h"
#include "estimator/covariance.h"
#include "estimator/factors.h"
#include "estimator/fault_search.h"

namespace adt::est {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Usable(FixStatus s) { return s == FixStatus::kFloat || s == FixStatus::kFix; }

// A moving-base solution enters when fixed, or float for a method that asks for floats.
bool BaselineStatusUsed(const MethodOptions& method, FixStatus s) {
  return s == FixStatus::kFix || (method.use_float_baselines && s == FixStatus::kFloat);
}

bool FiniteAndBounded(const Eigen::Vector3d& v, double bound) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= bound;
}

}  // namespace

EpochEstimator::EpochEstimator(const MethodOptions& method, const EstimatorOptions& options,
                               const adt::AntennaLayout& layout)
    : method_(method), options_(options), layout_(layout), search_chi2_(method.search_false_alarm) {
  for (int i = 0; i < kNumAntennas; ++i) p_AJ_S_[i] = -layout_.p_JA(i);
  const Eigen::Vector3d d12 = layout_.p_JA(1) - layout_.p_JA(0);
  const Eigen::Vector3d d34 = layout_.p_JA(3) - layout_.p_JA(2);
  alpha12_rad_ = std::atan2(d12.y(), d12.x());
  alpha34_rad_ = std::atan2(d34.y(), d34.x());
  epsilon12_rad_ = std::atan2(d12.z(), d12.head<2>().norm());
  epsilon34_rad_ = std::atan2(d34.z(), d34.head<2>().norm());
}

bool EpochEstimator::BuildProblem(const adt::GnssEpoch& epoch, EpochProblem* p, StateVector* x0,
                                  adt::StateEstimate* est, const FactorMask* excluded, bool keep_unanchored) const {
  p->Clear();
  const FactorMask none;
  const FactorMask& mask = excluded != nullptr ? *excluded : none;
  est->clas_verdict.fill(FactorVerdict::kAbsent);
  est->rtk_verdict.fill(FactorVerdict::kAbsent);
  est->moving_base_verdict.fill(FactorVerdict::kAbsent);
  est->length_verdict.fill(FactorVerdict::kAbsent);
  est->clas_reason.fill(FactorReason::kNone);
  est->rtk_reason.fill(FactorReason::kNone);
  est->moving_base_reason.fill(FactorReason::kNone);
  est->length_reason.fill(FactorReason::kNone);
  est->hinge_verdict = FactorVerdict::kAbsent;
  est->hinge_reason = FactorReason::kNone;
  const double bound = options_.max_abs_coordinate_m;

  std::array<bool, kNumAntennas> absolute{};
  std::array<bool, kNumAntennas> guessed{};
  std::array<Eigen::Vector3d, kNumAntennas> guess{};
  // Refused (bad data) or excluded by the caller's mask: rejected, with the reason if known here.
  auto refuse = [&](FactorId id, bool masked) {
    VerdictOf(est, id) = FactorVerdict::kRejected;
    if (!masked) ReasonOf(est, id) = FactorReason::kBadData;
  };
  auto accept = [&](FactorId id, CovarianceCheck check) {
    VerdictOf(est, id) = FactorVerdict::kUsed;
    if (check == CovarianceCheck::kFloored) ReasonOf(est, id) = FactorReason::kSigmaFloor;
    if (check == CovarianceCheck::kShrunk) ReasonOf(est, id) = FactorReason::kCorrelationShrunk;
  };
  auto add_absolute = [&](FactorKind kind, const std::array<PositionSolution, kNumAntennas>& source, RobustLoss loss,
                          double k) {
    // The shared fraction is that of the antenna reporting the smallest horizontal variance.
    double best_variance_m2 = kNaN;
    for (const PositionSolution& s : source) {
      const double v = s.cov_W(0, 0) + s.cov_W(1, 1);
      if (s.status == FixStatus::kFix && v > 0.0 && !(v >= best_variance_m2)) best_variance_m2 = v;
    }
    for (int i = 0; i < kNumAntennas; ++i) {
      const PositionSolution& s = source[i];
      if (!Usable(s.status)) continue;
      const FactorId id{kind, i};
      Eigen::Matrix3d w;
      CovarianceCheck check = CovarianceCheck::kNotFinite;
      if (mask.Has(id) || !FiniteAndBounded(s.p_W, bound) || !Usable(check = SqrtInformation(s.cov_W, options_, &w))) {
        refuse(id, mask.Has(id));
        continue;
      }
      // Float adds a per-antenna error that swamps the shared part: modelled as not shared.
      const bool fix = s.status == FixStatus::kFix;
      const double shared =
          !fix ? 0.0
               : AntennaSharedFraction(kind == FactorKind::kClas ? ClasSharedFraction() : options_.rtk_shared_fraction,
                                       best_variance_m2, s.cov_W(0, 0) + s.cov_W(1, 1));
      // The fault search weights a fixed CLAS by its independent part (its chi-square is then
      // honest); the common part is a translation every CLAS shares.
      const double search_shared = method_.fault_search && fix && kind == FactorKind::kClas ? SearchSharedFraction() : 0.0;
      const double scale = 1.0 / std::sqrt(1.0 - search_shared);
      Factor& f = p->Add(PositionFactor(kind, i, s.p_W, scale == 1.0 ? w : Eigen::Matrix3d(scale * w), RobustKernel{loss, k}));
      SetPositionErrorModel(kind == FactorKind::kClas ? kSourceClasCommon : kSourceRtkCommon, shared, &f, scale);
      accept(id, check);
      absolute[i] = true;
      if (!guessed[i]) {
        guess[i] = s.p_W;
        guessed[i] = true;
      }
    }
  };
  if (method_.use_clas) add_absolute(FactorKind::kClas, epoch.clas, method_.clas_loss, method_.clas_loss_sigmas);
  if (method_.use_rtk) add_absolute(FactorKind::kRtk, epoch.rtk, method_.rtk_loss, method_.rtk_loss_sigmas);

  // Moving-base candidates and the components they join.
  std::array<int, kNumAntennas> component = {0, 1, 2, 3};
  auto find = [&](int a) {
    while (component[a] != a) a = component[a];
    return a;
  };
  std::array<bool, kNumPairs> candidate{};
  std::array<Eigen::Matrix3d, kNumPairs> mb_w{};
  std::array<CovarianceCheck, kNumPairs> mb_check{};
  if (method_.use_moving_base) {
    for (int m = 0; m < kNumPairs; ++m) {
      const BaselineSolution& s = epoch.moving_base[m];
      if (!BaselineStatusUsed(method_, s.status)) continue;
      const FactorId id{FactorKind::kMovingBase, m};
      if (mask.Has(id) || !FiniteAndBounded(s.b_W, bound) ||
          !Usable(mb_check[m] = SqrtInformation(s.cov_W, options_, &mb_w[m]))) {
        refuse(id, mask.Has(id));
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
  for (int i = 0; i < kNumAntennas; ++i) p->active[i] = keep_unanchored || component_absolute[find(i)];
  // Baselines inside an undetermined component have nothing to anchor them: left out (absent).
  for (int m = 0; m < kNumPairs; ++m) {
    if (!candidate[m] || !p->active[kPairs[m].base]) continue;
    Factor& f = p->Add(MovingBaseFactor(m, epoch.moving_base[m].b_W, mb_w[m],
                                        RobustKernel{method_.moving_base_loss, method_.moving_base_loss_sigmas}));
    SetBaselineErrorModel(options_.moving_base_antenna_fraction, &f);
    accept(FactorId{FactorKind::kMovingBase, m}, mb_check[m]);
  }
  if (method_.use_baseline_length) {
    const double lengths[2] = {layout_.length_12_m(), layout_.length_34_m()};
    for (int k = 0; k < 2; ++k) {
      const int a = 2 * k;
      if (!p->active[a] || !p->active[a + 1]) continue;
      const FactorId id{FactorKind::kLength, k};
      if (mask.Has(id)) {
        refuse(id, true);
        continue;
      }
      Factor& f = p->Add(LengthFactor(k, a, a + 1, lengths[k], options_.baseline_length_sigma_m,
                                      RobustKernel{method_.baseline_length_loss, method_.baseline_length_loss_sigmas}));
      SetExactPrior(&f);
      accept(id, CovarianceCheck::kOk);
    }
  }

  // Initial guess: absolute measurement, else carried along fixed baselines, else last epoch.
  bool changed = true;
  while (changed) {
    changed = false;
    for (int k = 0; k < p->num_factors; ++k) {
      const Factor& f = p->factors[k];
      if (f.id.kind != FactorKind::kMovingBase) continue;
      const int base = f.variables[0], rover = f.variables[1];
      if (guessed[base] && !guessed[rover]) {
        guess[rover] = guess[base] + f.z;
        guessed[rover] = changed = true;
      } else if (guessed[rover] && !guessed[base]) {
        guess[base] = guess[rover] - f.z;
        guessed[base] = changed = true;
      }
    }
  }
  // The joint, beside a baseline inside a section, once all four antennas are solved for and have
  // a guess (its weight depends on the sections' headings: the roll each section ignores moves its
  // joint sideways).
  if (method_.use_hinge && p->HasSectionBaseline()) {
    bool all = true;
    for (int i = 0; i < kNumAntennas; ++i) all = all && p->active[i] && (guessed[i] || previous_valid_[i]);
    const FactorId id{FactorKind::kHinge, 0};
    if (all && mask.Has(id)) {
      refuse(id, true);
    } else if (all) {
      std::array<Eigen::Vector3d, kNumAntennas> g;
      for (int i = 0; i < kNumAntennas; ++i) g[i] = guessed[i] ? guess[i] : previous_p_WA_W_[i];
      const adt::TruckState s = adt::TruckStateFromAntennas(g, layout_, adt::ControlPointRotation::kYaw);
      Eigen::Matrix3d w;
      if (s.front_valid && s.rear_valid &&
          Usable(SqrtInformation(HingeMismatchCovariance(options_, layout_, s.heading_rad, s.heading_rear_rad, speed_mps_),
                                 options_, &w))) {
        p->Add(HingeFactor(layout_, w, RobustKernel{}));  // its error (the tilts) is its own
        accept(id, CovarianceCheck::kOk);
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
  if (n_active == 0 && !(keep_unanchored && p->num_factors > 0)) return false;
  if (n_active > 0) origin /= n_active;
  p->origin_W = origin;
  x0->setZero();
  for (int i = 0; i < kNumAntennas; ++i) {
    if (p->active[i] && guessed[i]) x0->segment<3>(3 * i) = guess[i] - origin;
  }
  for (int k = 0; k < p->num_factors; ++k) {
    Factor& f = p->factors[k];
    if (f.id.kind == FactorKind::kClas || f.id.kind == FactorKind::kRtk) f.z -= origin;
  }
  return true;
}

void EpochEstimator::Evaluate(const EpochProblem& p, const StateVector& x, adt::StateEstimate* est,
                              StateMatrix* cov_out) const {
  // Verdicts at the solution: down-weighted when beyond the kernel's threshold.
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    if (f.kernel.IsDownWeighting(f.SquaredNorm(x))) {
      VerdictOf(est, f.id) = FactorVerdict::kDownWeighted;
      ReasonOf(est, f.id) = FactorReason::kKernel;
    }
  }

  // Solution covariance under the error model (covariance.h).
  StateMatrix cov = StateMatrix::Identity();
  const bool cov_ok = EstimateCovariance(p, x, &cov);
  if (cov_out != nullptr) *cov_out = cov;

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
  const adt::ControlPointRotation rotation = RotationOf(options_.control_point_model);
  adt::TruckStateJacobian jac;
  const adt::TruckState state =
      adt::TruckStateFromAntennas(p_A, layout_, rotation, &jac, AttitudeOptionsOf(options_, cov_ok ? &cov : nullptr));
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
    // Propagated antenna errors plus the attitude the control-point model ignores.
    est->cov_WC_W = jac.control_point * cov * jac.control_point.transpose() +
                    ControlPointModelCovarianceAt(options_, layout_, state.heading_rad, state.heading_rear_rad,
                                                  speed_mps_);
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
    auto redescending = [](const RobustKernel& k) {
      return k.loss == RobustLoss::kCauchy || k.loss == RobustLoss::kGemanMcClure || k.loss == RobustLoss::kDcs;
    };
    bool any_redescending = false;
    for (int k = 0; k < problem->num_factors; ++k) any_redescending = any_redescending || redescending(problem->factors[k].kernel);
    if (any_redescending) {  // the copy only when needed (it is most of a clean epoch's bookkeeping)
      EpochProblem convex = *problem;
      for (int k = 0; k < convex.num_factors; ++k) {
        if (redescending(convex.factors[k].kernel)) convex.factors[k].kernel.loss = RobustLoss::kHuber;
      }
      SolveWith(options_.solver, convex, options_, x);
    }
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

bool EpochEstimator::SolveSearch(const adt::GnssEpoch& epoch, const FactorMask& mask, EpochProblem* problem,
                                 StateVector* x, adt::StateEstimate* est) {
  *est = adt::StateEstimate();
  est->t_sec = epoch.t_sec;
  EpochProblem full;
  StateVector x0;
  if (!BuildProblem(epoch, &full, &x0, est, &mask)) return SolveMasked(epoch, mask, problem, x, est);
  // Held faults: excluded before the search while their memory lasts, unless that would leave
  // an antenna undetermined that the epoch determines.
  FactorMask held_mask = mask;
  SlotMask held_now{};
  // Copies of the problem without held faults, made only when some are held.
  EpochProblem unheld;
  StateVector unheld_x0 = StateVector::Zero();
  adt::StateEstimate unheld_est;
  if (method_.search_hold) {
    for (int slot = 0; slot < kNumFactorSlots; ++slot) {
      HeldFault& h = held_[slot];
      if (!h.active) continue;
      const FactorId id = SlotId(slot);
      const double age = epoch.t_sec - h.t_last_sec;
      if (full.Find(id) < 0 || !(age >= 0.0) || age > method_.search_temporal_max_gap_sec) {
        h.active = false;
        continue;
      }
      // One that no longer shows its offset goes back to the search while its release counts
      // (left out, a correct baseline would leave its antenna to its CLAS for those epochs).
      if (h.release_count > 0) continue;
      held_mask.Set(id);
      held_now[slot] = true;
    }
    bool held_any = false;
    for (bool b : held_now) held_any = held_any || b;
    if (held_any) {
      EpochProblem held_problem;
      StateVector held_x0;
      adt::StateEstimate held_est = *est;
      if (BuildProblem(epoch, &held_problem, &held_x0, &held_est, &held_mask) && held_problem.active == full.active) {
        unheld = full;
        unheld_x0 = x0;
        unheld_est = *est;
        full = held_problem;
        x0 = held_x0;
        *est = held_est;
      } else {
        held_now = SlotMask{};
      }
    }
  }
  TemporalPrior temporal;
  const bool predicted = method_.search_temporal && PredictGeometry(epoch.t_sec, full.origin_W, &temporal);
  const FaultPriors priors = MakeFaultPriors(epoch, method_);
  FaultSearchResult r = SearchFaults(full, x0, priors, search_chi2_, method_.search_cost_per_dim, options_, problem, x,
                                     predicted ? &temporal : nullptr);
  bool any_held = false;
  for (bool b : held_now) any_held = any_held || b;
  if (any_held && (r.degraded || problem->active != unheld.active)) {
    // The held faults left nothing consistent that determines every antenna: without them.
    held_now = SlotMask{};
    full = unheld;
    x0 = unheld_x0;
    *est = unheld_est;
    r = SearchFaults(full, x0, priors, search_chi2_, method_.search_cost_per_dim, options_, problem, x,
                     predicted ? &temporal : nullptr);
  }
  // Every hypothesis is scored with the hinge (dropping it would make leaving out baselines
  // cheaper); the chosen set keeps it only beside a baseline inside a section.
  const bool hinge_dropped = problem->DropHingeWithoutSectionBaseline();
  if (hinge_dropped) SolveWith(options_.solver, *problem, options_, x);
  last_search_ = r;
  est->report.iterations = r.solves;  // solves, for the search (each a few Newton steps)
  est->report.termination = x->allFinite() ? SolveTermination::kConverged : SolveTermination::kFailed;
  est->report.initial_cost = 0.5 * r.statistic;
  est->report.final_cost = Cost(*problem, *x);
  if (!x->allFinite()) return SolveMasked(epoch, mask, problem, x, est);
  std::array<bool, kNumPairs> compensated{};
  std::array<double, kNumAntennas> age_used{};
  if (method_.search_stale_base_compensation && !r.degraded) {
    CompensateStaleBases(epoch, mask, problem, x, &compensated, &age_used);
    est->report.final_cost = Cost(*problem, *x);
  }
  StateMatrix cov;
  Evaluate(*problem, *x, est, &cov);
  if (method_.search_hold) UpdateHeldFaults(epoch, full, *x, r, held_now, *est, predicted ? &temporal : nullptr);
  // The chosen solution joins the temporal memory when it has all four antennas.
  bool all = true;
  for (bool v : est->antenna_valid) all = all && v;
  if (all) {
    chosen_history_[0] = chosen_history_[1];
    chosen_history_[1] = ChosenSolution{true, epoch.t_sec, est->p_WA_W, cov, BaselineComponents(*problem)};
  }
  if (method_.search_stale_base_compensation) UpdateBaseTracks(epoch, mask, *problem, *est, compensated, age_used);
  // Held baseline faults corrected by their offset enter the output only: the memory above
  // (prediction, held offsets, base tracks) stays with the solution that leaves them out, so an
  // error of a held offset cannot feed the prediction that checks it (a first version that fed
  // it excluded correct baselines in bursts of wrong fixes).
  std::array<bool, kNumPairs> held_compensated{};
  if (method_.search_hold && method_.search_hold_compensation && !r.degraded) {
    SlotMask still_held{};
    for (int slot = 0; slot < kNumFactorSlots; ++slot) {
      still_held[slot] = held_now[slot] && held_[slot].active && held_[slot].release_count == 0;
    }
    CompensateHeldFaults(epoch, still_held, predicted ? &temporal : nullptr, problem, x, &held_compensated);
    if (std::any_of(held_compensated.begin(), held_compensated.end(), [](bool b) { return b; })) {
      est->report.final_cost = Cost(*problem, *x);
      Evaluate(*problem, *x, est);
    }
  }
  for (int slot = 0; slot < kNumFactorSlots; ++slot) {
    const FactorId id = SlotId(slot);
    const bool dropped = r.excluded[slot] || (VerdictOf(est, id) == FactorVerdict::kUsed && problem->Find(id) < 0 &&
                                              full.Find(id) >= 0);
    if (!dropped) continue;
    VerdictOf(est, id) = FactorVerdict::kRejected;
    const bool stale = id.kind == FactorKind::kMovingBase && std::isfinite(epoch.moving_base[id.index].age_sec) &&
                       epoch.moving_base[id.index].age_sec > 0.0;
    ReasonOf(est, id) = stale ? FactorReason::kBaseAge : FactorReason::kHypothesis;
  }
  if (hinge_dropped) {  // left out by its rule, as BuildProblem leaves it out: not a fault
    VerdictOf(est, FactorId{FactorKind::kHinge, 0}) = FactorVerdict::kAbsent;
    ReasonOf(est, FactorId{FactorKind::kHinge, 0}) = FactorReason::kNone;
  }
  for (int slot = 0; slot < kNumFactorSlots; ++slot) {
    if (held_now[slot]) ReasonOf(est, SlotId(slot)) = FactorReason::kTemporal;
  }
  // Compensated stale-base baselines are in the solution, altered: flagged with their reason.
  for (int m = 0; m < kNumPairs; ++m) {
    if (!compensated[m]) continue;
    VerdictOf(est, FactorId{FactorKind::kMovingBase, m}) = FactorVerdict::kDownWeighted;
    ReasonOf(est, FactorId{FactorKind::kMovingBase, m}) = FactorReason::kBaseAge;
  }
  // So are held baseline faults used corrected by their offset (reason: held).
  for (int m = 0; m < kNumPairs; ++m) {
    if (!held_compensated[m]) continue;
    VerdictOf(est, FactorId{FactorKind::kMovingBase, m}) = FactorVerdict::kDownWeighted;
    ReasonOf(est, FactorId{FactorKind::kMovingBase, m}) = FactorReason::kTemporal;
  }
  est->degraded = r.degraded;
  return true;
}

void EpochEstimator::UpdateHeldFaults(const adt::GnssEpoch& epoch, const EpochProblem& full, const StateVector& x,
                                      const FaultSearchResult& r, const SlotMask& held_now, const adt::StateEstimate& est,
                                      const TemporalPrior* temporal) {
  // The offset of a measurement against the chosen solution (world frame, m).
  auto offset = [&](FactorId id) -> Eigen::Vector3d {
    if (id.kind == FactorKind::kClas) return epoch.clas[id.index].p_W - est.p_WA_W[id.index];
    const AntennaPair& pair = kPairs[id.index];
    return epoch.moving_base[id.index].b_W - (est.p_WA_W[pair.rover] - est.p_WA_W[pair.base]);
  };
  for (int slot = 0; slot < kNumFactorSlots; ++slot) {
    const FactorId id = SlotId(slot);
    if (id.kind != FactorKind::kClas && id.kind != FactorKind::kMovingBase) continue;
    if (id.kind == FactorKind::kClas && !est.antenna_valid[id.index]) continue;
    if (id.kind == FactorKind::kMovingBase &&
        !(est.antenna_valid[kPairs[id.index].base] && est.antenna_valid[kPairs[id.index].rover])) {
      continue;
    }
    HeldFault& h = held_[slot];
    if (held_now[slot] || (h.active && h.release_count > 0)) {
      // Still the held offset, or back to none (nearest of the two: a wrong fix holds until a
      // re-fix; the solution without it is only as good as what is left).
      const Eigen::Vector3d d = offset(id);
      if ((d - h.offset_W).norm() < d.norm()) {
        h.t_last_sec = epoch.t_sec;
        h.release_count = 0;
      } else if (++h.release_count >= method_.search_hold_release_epochs) {
        h.active = false;
      } else {
        h.t_last_sec = epoch.t_sec;
      }
      continue;
    }
    // A new exclusion by the search for an offset beyond the test is remembered.
    if (!r.excluded[slot] || r.degraded || h.active) continue;
    const int k = full.Find(id);
    if (k < 0 || full.factors[k].SquaredNorm(x) <= search_chi2_.Quantile(full.factors[k].dim)) continue;
    h = HeldFault{};
    h.active = true;
    h.offset_W = offset(id);
    h.t_last_sec = epoch.t_sec;
    if (id.kind != FactorKind::kMovingBase || temporal == nullptr || !temporal->valid) continue;
    const AntennaPair& pair = kPairs[id.index];
    const std::array<int, kNumAntennas>& tied = chosen_history_[1].component;
    if (tied[pair.base] == tied[pair.rover]) {
      // Against the predicted geometry: the solution that drops the baseline leaves its antenna
      // to its CLAS (cm), the prediction from solutions tied by fixed baselines is mm off over
      // one epoch; with float CLAS beside them it is less sure, and its covariance says so.
      // Two antennas no baseline tied in the last solution are predicted by their CLAS: an
      // offset against that is CLAS's error again (slow: the same one), not a measurement.
      h.predicted_offset_W = epoch.moving_base[id.index].b_W - (temporal->p_pred[pair.rover] - temporal->p_pred[pair.base]);
      h.predicted_offset_cov_W = PredictedBaselineCovariance(*temporal, pair.base, pair.rover);
      h.offset_predicted = true;
    }
  }
}

namespace {

bool UsableBaseline(const BaselineSolution& b, const EstimatorOptions& options, Eigen::Matrix3d* w) {
  return b.status == FixStatus::kFix && FiniteAndBounded(b.b_W, options.max_abs_coordinate_m) &&
         Usable(SqrtInformation(b.cov_W, options, w));
}

}  // namespace

void EpochEstimator::CompensateHeldFaults(const adt::GnssEpoch& epoch, const SlotMask& held_now,
                                          const TemporalPrior* temporal, EpochProblem* problem, StateVector* x,
                                          std::array<bool, kNumPairs>* compensated) const {
  // A wrong fix is a wrong integer ambiguity: the baseline is off by a constant offset until the
  // receiver re-fixes. Corrected by the offset held since the onset, it ties its antenna to the
  // others again instead of leaving it to its CLAS. The corrected set must pass the search's
  // test, each corrected baseline its own, and the solution the prediction (a re-fix jumps the
  // measurement back by the offset: the corrected one then jumps away from the geometry).
  // Greedy: all held baselines together, else one at a time. Only baselines through an antenna
  // that no baseline as measured ties to the others: where one does, a corrected baseline adds
  // little, and an error of its offset would pull against it.
  std::array<bool, kNumAntennas> tied{};
  for (int k = 0; k < problem->num_factors; ++k) {
    const Factor& f = problem->factors[k];
    if (f.id.kind == FactorKind::kMovingBase) tied[f.variables[0]] = tied[f.variables[1]] = true;
  }
  std::array<int, kNumPairs> candidates{};
  std::array<Eigen::Matrix3d, kNumPairs> w{};
  int n = 0;
  for (int m = 0; m < kNumPairs; ++m) {
    const FactorId id{FactorKind::kMovingBase, m};
    const HeldFault& h = held_[SlotIndex(id)];
    const BaselineSolution& b = epoch.moving_base[m];
    if (!held_now[SlotIndex(id)] || !h.active || !h.offset_predicted || problem->Find(id) >= 0) continue;
    // A baseline against an old base epoch is not a constant offset (stale-base compensation).
    if (std::isfinite(b.age_sec) && b.age_sec > 0.0) continue;
    if (!problem->active[kPairs[m].base] || !problem->active[kPairs[m].rover]) continue;
    if (tied[kPairs[m].base] && tied[kPairs[m].rover]) continue;
    // Corrected, the baseline is as uncertain as its measurement and the held offset together.
    BaselineSolution corrected = b;
    corrected.cov_W = b.cov_W + h.predicted_offset_cov_W;
    if (!UsableBaseline(corrected, options_, &w[n])) continue;
    candidates[n++] = m;
  }
  if (n == 0) return;
  const bool use_temporal = temporal != nullptr && temporal->valid &&
                            std::all_of(problem->active.begin(), problem->active.end(), [](bool a) { return a; });
  auto attempt = [&](const std::array<bool, kNumPairs>& add) {
    EpochProblem trial = *problem;
    std::array<int, kNumPairs> index{};
    int added = 0;
    for (int j = 0; j < n; ++j) {
      const int m = candidates[j];
      if (!add[m]) continue;
      index[added++] = trial.num_factors;
      Factor& f = trial.Add(MovingBaseFactor(m, epoch.moving_base[m].b_W - held_[SlotIndex(FactorId{FactorKind::kMovingBase, m})].predicted_offset_W,
                                             w[j], RobustKernel{method_.moving_base_loss, method_.moving_base_loss_sigmas}));
      SetBaselineErrorModel(options_.moving_base_antenna_fraction, &f);
    }
    StateVector xt = *x;
    SolveWith(options_.solver, trial, options_, &xt);
    if (!xt.allFinite()) return false;
    int dof = 0;
    bool passes = Statistic(trial, xt, &dof) <= search_chi2_.Quantile(dof);
    for (int k = 0; k < added; ++k) passes = passes && trial.factors[index[k]].SquaredNorm(xt) <= search_chi2_.Quantile(3);
    if (use_temporal) passes = passes && TemporalStatistic(*temporal, xt) <= search_chi2_.Quantile(9);
    if (!passes) return false;
    *problem = trial;
    *x = xt;
    for (int m = 0; m < kNumPairs; ++m) (*compensated)[m] = (*compensated)[m] || add[m];
    return true;
  };
  std::array<bool, kNumPairs> all{};
  for (int j = 0; j < n; ++j) all[candidates[j]] = true;
  if (attempt(all) || n == 1) return;
  for (int j = 0; j < n; ++j) {
    std::array<bool, kNumPairs> one{};
    one[candidates[j]] = true;
    attempt(one);
  }
}

void EpochEstimator::BaseTrack::Push(double t_sec, const Eigen::Vector3d& p_W) {
  if (size == kTrackLength) {
    std::move(points.begin() + 1, points.end(), points.begin());
    --size;
  }
  points[size++] = TrackPoint{t_sec, p_W};
}

void EpochEstimator::UpdateBaseTracks(const adt::GnssEpoch& epoch, const FactorMask& mask, const EpochProblem& problem,
                                      const adt::StateEstimate& est, const std::array<bool, kNumPairs>& compensated,
                                      const std::array<double, kNumAntennas>& age_used) {
  for (int a = 0; a < kNumAntennas; ++a) {
    BaseTrack& track = base_track_[a];
    if (track.size > 0 && !(epoch.t_sec > track.points[track.size - 1].t_sec - 2.0)) track.size = 0;  // time went back
    int n = 0, kept = 0, comp = 0;
    Eigen::Vector3d implied = Eigen::Vector3d::Zero();
    for (int m = 0; m < kNumPairs; ++m) {
      Eigen::Matrix3d w;
      if (kPairs[m].base != a || mask.moving_base[m] || !UsableBaseline(epoch.moving_base[m], options_, &w)) continue;
      ++n;
      kept += problem.Find(FactorId{FactorKind::kMovingBase, m}) >= 0 && !compensated[m];
      if (compensated[m]) {
        ++comp;
        implied += est.p_WA_W[kPairs[m].rover] - epoch.moving_base[m].b_W;
      }
    }
    if (comp > 0 && est.antenna_valid[a]) {
      // Stale: the rovers put the base where it was at t - age.
      track.Push(epoch.t_sec - age_used[a], implied / comp);
    } else if (n > 0 && kept == n && est.antenna_valid[a]) {
      track.Push(epoch.t_sec, est.p_WA_W[a]);
      track.fitted_age_sec = -1.0;
    } else if (comp == 0) {
      track.fitted_age_sec = -1.0;
    }
  }
}

void EpochEstimator::CompensateStaleBases(const adt::GnssEpoch& epoch, const FactorMask& mask, EpochProblem* problem,
                                          StateVector* x, std::array<bool, kNumPairs>* compensated,
                                          std::array<double, kNumAntennas>* age_used) {
  // A baseline computed against the base's data of age tau measures x_rover(t) - x_base(t - tau)
  // = b + (x_base(t) - x_base(t - tau)): every pair with that base is off by the base's own
  // displacement. The base's trajectory (base_track_) gives it: a quadratic fitted to the last
  // second of it, evaluated at t, minus where the rovers put the base now (x_rover - b, the
  // base at t - tau). The corrected baselines then tie the base to the rovers again instead of
  // leaving it to its CLAS alone.
  constexpr double kFitWindowSec = 1.0;
  constexpr double kMaxAgeSec = 1.0;  // RTKLIB base ages seen: 0.1-1.0 s
  const Eigen::Vector3d origin = problem->origin_W;
  for (int a = 0; a < kNumAntennas; ++a) {
    const BaseTrack& track = base_track_[a];
    if (!problem->active[a] || track.size < 4) continue;
    // A stale base of a shifts the pairs with base a, and only those: all dropped, those with
    // rover a kept (else it is a fault of the antenna, not of its base data).
    std::array<int, kNumPairs> pairs{};
    std::array<Eigen::Matrix3d, kNumPairs> w{};
    int n = 0;
    bool stale_pattern = true;
    for (int m = 0; m < kNumPairs; ++m) {
      if (kPairs[m].base != a && kPairs[m].rover != a) continue;
      Eigen::Matrix3d wm;
      if (mask.moving_base[m] || !UsableBaseline(epoch.moving_base[m], options_, &wm)) continue;
      const bool kept = problem->Find(FactorId{FactorKind::kMovingBase, m}) >= 0;
      if (kPairs[m].rover == a) {
        stale_pattern = stale_pattern && kept;
      } else if (kept) {
        stale_pattern = false;
      } else if (problem->active[kPairs[m].rover]) {
        w[n] = wm;
        pairs[n++] = m;
      }
    }
    if (!stale_pattern || n == 0) continue;
    double age_sec = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < n; ++k) {
      if (std::isfinite(epoch.moving_base[pairs[k]].age_sec)) age_sec = epoch.moving_base[pairs[k]].age_sec;
    }
    if (std::isfinite(age_sec) && !(age_sec > 0.0)) continue;  // the receiver says its base data is current
    // Where the rovers put the base (q_then below) is only as good as the rovers' positions: a
    // rover that no kept baseline ties to another antenna is left to its CLAS, and a displacement
    // measured from a float CLAS restates its error (decimetres) as the base's motion. q_then comes
    // from rovers tied by a kept baseline or with a used fixed CLAS (cm), and without one the pairs
    // stay excluded; the displacement, the base's own, then corrects every pair of the base.
    const std::array<int, kNumAntennas> tied = BaselineComponents(*problem);
    auto rover_anchors = [&](int r) {
      if (epoch.clas[r].status == adt::FixStatus::kFix && problem->Find(FactorId{FactorKind::kClas, r}) >= 0) return true;
      for (int o = 0; o < kNumAntennas; ++o) {
        if (o != r && tied[o] == tied[r]) return true;
      }
      return false;
    };
    // Where the rovers put the base now (weighted mean of x_rover - b), relative to the origin.
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int j = 0; j < n; ++j) {
      const int m = pairs[j];
      if (!rover_anchors(kPairs[m].rover)) continue;
      const Eigen::Matrix3d wtw = w[j].transpose() * w[j];
      info += wtw;
      rhs += wtw * (x->segment<3>(3 * kPairs[m].rover) - epoch.moving_base[m].b_W);
    }
    if (info.isZero()) continue;
    const Eigen::Vector3d q_then = info.ldlt().solve(rhs);
    // The trajectory's points of the last kFitWindowSec, relative to the origin, sorted by time.
    std::array<TrackPoint, kTrackLength> pts{};
    int np = 0;
    for (int k = 0; k < track.size; ++k) {
      const TrackPoint& p = track.points[k];
      if (p.t_sec >= epoch.t_sec - kFitWindowSec - kMaxAgeSec && p.t_sec < epoch.t_sec) pts[np++] = TrackPoint{p.t_sec, p.p_W - origin};
    }
    std::sort(pts.begin(), pts.begin() + np, [](const TrackPoint& u, const TrackPoint& v) { return u.t_sec < v.t_sec; });
    if (np < 4) continue;
    if (!std::isfinite(age_sec)) {
      age_sec = track.fitted_age_sec;
      if (!(age_sec > 0.0)) {
        // Not reported: the age at which the trajectory passes nearest q_then (onset; held after).
        double best = std::numeric_limits<double>::infinity();
        for (int k = 0; k + 1 < np; ++k) {
          const Eigen::Vector3d d = pts[k + 1].p_W - pts[k].p_W;
          const double den = d.squaredNorm();
          const double u = den > 0.0 ? std::clamp(d.dot(q_then - pts[k].p_W) / den, 0.0, 1.0) : 0.0;
          const double dist = (pts[k].p_W + u * d - q_then).norm();
          if (dist < best) {
            best = dist;
            age_sec = epoch.t_sec - (pts[k].t_sec + u * (pts[k + 1].t_sec - pts[k].t_sec));
          }
        }
      }
    }
    if (!(age_sec > 0.0) || age_sec > kMaxAgeSec) continue;
    // The base at t: a quadratic in time fitted to the trajectory (with this epoch's q_then at
    // t - age) over the window, evaluated at t.
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 3> moments = Eigen::Matrix3d::Zero();  // columns: E, N, U
    double t_min = epoch.t_sec - age_sec, t_max = t_min;
    auto add_point = [&](double t, const Eigen::Vector3d& p) {
      const double s = t - epoch.t_sec;
      const Eigen::Vector3d phi(1.0, s, s * s);
      normal += phi * phi.transpose();
      moments += phi * p.transpose();
      t_min = std::min(t_min, t);
      t_max = std::max(t_max, t);
    };
    add_point(epoch.t_sec - age_sec, q_then);
    for (int k = 0; k < np; ++k) {
      if (pts[k].t_sec >= epoch.t_sec - age_sec - kFitWindowSec) add_point(pts[k].t_sec, pts[k].p_W);
    }
    if (t_max - t_min < 0.2) continue;
    Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::Matrix3d coef = ldlt.solve(moments);
    const Eigen::Vector3d p_now = coef.row(0).transpose();
    if (!p_now.allFinite()) continue;
    const Eigen::Vector3d displacement = p_now - q_then;
    EpochProblem trial = *problem;
    std::array<int, kNumPairs> index{};
    for (int j = 0; j < n; ++j) {
      const int m = pairs[j];
      index[j] = trial.num_factors;
      Factor& f = trial.Add(MovingBaseFactor(m, epoch.moving_base[m].b_W - displacement, w[j],
                                             RobustKernel{method_.moving_base_loss, method_.moving_base_loss_sigmas}));
      SetBaselineErrorModel(options_.moving_base_antenna_fraction, &f);
    }
    StateVector xt = *x;
    SolveWith(options_.solver, trial, options_, &xt);
    if (!xt.allFinite()) continue;
    // The corrected set must pass the search's test, and so must each corrected baseline.
    int dof = 0;
    bool passes = Statistic(trial, xt, &dof) <= search_chi2_.Quantile(dof);
    for (int j = 0; j < n; ++j) passes = passes && trial.factors[index[j]].SquaredNorm(xt) <= search_chi2_.Quantile(3);
    if (!passes) continue;
    *problem = trial;
    *x = xt;
    for (int j = 0; j < n; ++j) (*compensated)[pairs[j]] = true;
    (*age_used)[a] = age_sec;
    base_track_[a].fitted_age_sec = std::isfinite(epoch.moving_base[pairs[0]].age_sec) ? -1.0 : age_sec;
  }
}

bool EpochEstimator::PredictGeometry(double t_sec, const Eigen::Vector3d& origin_W, TemporalPrior* prior) const {
  const ChosenSolution& older = chosen_history_[0];
  const ChosenSolution& last = chosen_history_[1];
  const double gap = method_.search_temporal_max_gap_sec;
  const double dt = t_sec - last.t_sec;
  if (!older.valid || !last.valid || !(dt > 0.0) || dt > gap) return false;
  const double dt_history = last.t_sec - older.t_sec;
  if (!(dt_history > 0.0) || dt_history > gap) return false;
  // Constant velocity of each antenna over the last two solutions. Their errors are mostly
  // common in time (slow CLAS terms), so the prediction's covariance is the last one's.
  std::array<Eigen::Vector3d, kNumAntennas> p_pred;
  for (int i = 0; i < kNumAntennas; ++i) {
    p_pred[i] = last.p_WA_W[i] + (last.p_WA_W[i] - older.p_WA_W[i]) * (dt / dt_history) - origin_W;
  }
  return MakeTemporalPrior(p_pred, last.cov, method_.search_temporal_sigma_m, prior);
}

void EpochEstimator::RunConsistencyChecks(const adt::GnssEpoch& epoch, FactorMask* mask) {
  BaselineCandidates c;
  for (int m = 0; m < kNumPairs; ++m) {
    const BaselineSolution& s = epoch.moving_base[m];
    Eigen::Matrix3d w;
    c.present[m] = BaselineStatusUsed(method_, s.status) && !mask->moving_base[m] &&
                   FiniteAndBounded(s.b_W, options_.max_abs_coordinate_m) &&
                   Usable(SqrtInformation(s.cov_W, options_, &w));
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
  const FactorNorms n = SquaredNorms(p, x);
  int num_absolute = 0;
  for (int k = 0; k < p.num_factors; ++k) {
    const FactorKind kind = p.factors[k].id.kind;
    num_absolute += kind == FactorKind::kClas || kind == FactorKind::kRtk;
  }
  double worst = 1.0;
  int index = -1;
  // A position factor is gated only while another one remains (the epoch keeps an anchor).
  for (int k = 0; k < p.num_factors; ++k) {
    const FactorKind kind = p.factors[k].id.kind;
    if (kind == FactorKind::kLength || kind == FactorKind::kHinge) continue;  // the truck's model, not a measurement
    if (kind != FactorKind::kMovingBase && num_absolute <= 1) continue;
    if (n[k] / q3 > worst) {
      worst = n[k] / q3;
      index = k;
    }
  }
  if (index < 0) return false;
  mask->Set(p.factors[index].id);
  defence_.Set(p.factors[index].id, RejectReason::kGate);
  return true;
}

double EpochEstimator::ClasSharedFraction() const {
  // Unknown speed (start, gaps): static. The static fraction is the larger, so the common part
  // that cancels in the angles is not overstated for long.
  const double moving = std::isfinite(speed_mps_) ? std::min(speed_mps_ / options_.clas_moving_speed_mps, 1.0) : 0.0;
  return options_.clas_shared_fraction + (options_.clas_shared_fraction_moving - options_.clas_shared_fraction) * moving;
}

double EpochEstimator::SearchSharedFraction() const {
  // Unknown speed: the smaller fraction (weaker CLAS weights), so the test does not overstate.
  const double f = std::isfinite(speed_mps_)
                       ? ClasSharedFraction()
                       : std::min(options_.clas_shared_fraction, options_.clas_shared_fraction_moving);
  return std::min(f, 0.99);
}

void EpochEstimator::UpdateSpeed(const adt::StateEstimate& est) {
  // Speed over at least kSpeedWindowSec of the estimator's own mean antenna position: over one
  // epoch the per-antenna noise would look like motion. Time going backwards restarts it.
  constexpr double kSpeedWindowSec = 1.0;
  constexpr double kSpeedMaxGapSec = 5.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i = 0; i < kNumAntennas; ++i) {
    if (est.antenna_valid[i]) {
      mean += est.p_WA_W[i];
      ++n;
    }
  }
  if (n < kNumAntennas || !std::isfinite(est.t_sec)) return;
  mean /= n;
  const double dt = est.t_sec - speed_anchor_t_sec_;
  if (!speed_anchor_valid_ || !(dt >= 0.0) || dt > kSpeedMaxGapSec) {
    speed_anchor_valid_ = true;
    speed_anchor_t_sec_ = est.t_sec;
    speed_anchor_p_W_ = mean;
    if (!(dt >= 0.0) || dt > kSpeedMaxGapSec) speed_mps_ = kNaN;
    return;
  }
  if (dt < kSpeedWindowSec) return;
  speed_mps_ = (mean - speed_anchor_p_W_).norm() / dt;
  speed_anchor_t_sec_ = est.t_sec;
  speed_anchor_p_W_ = mean;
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
  if (checks && !method_.fault_search) RunConsistencyChecks(epoch, &mask);

  adt::StateEstimate est;
  EpochProblem problem;
  StateVector x;
  bool solved = method_.fault_search ? SolveSearch(epoch, mask, &problem, &x, &est)
                                     : SolveMasked(epoch, mask, &problem, &x, &est);
  if (method_.chi2_gate && !method_.fault_search) {
    for (int g = 0; solved && g < method_.gate_max_rejections && GateOnce(problem, x, &mask); ++g) {
      solved = SolveMasked(epoch, mask, &problem, &x, &est);
      ++defence_.gate_resolves;
    }
  }
  // Every rejection carries its reason: the defence's, or bad data (BuildProblem).
  for (int slot = 0; slot < kNumFactorSlots; ++slot) {
    const FactorId id = SlotId(slot);
    if (VerdictOf(&est, id) != FactorVerdict::kRejected) continue;
    FactorReason& reason = ReasonOf(&est, id);
    const bool model = id.kind == FactorKind::kLength || id.kind == FactorKind::kHinge;  // only a caller masks them
    if (reason == FactorReason::kNone) reason = model ? FactorReason::kCaller : defence_.Get(id);
    if (!model) defence_.Set(id, reason);
  }

  for (int i = 0; i < kNumAntennas; ++i) {
    if (est.antenna_valid[i]) {
      previous_p_WA_W_[i] = est.p_WA_W[i];
      previous_valid_[i] = true;
    }
  }
  UpdateSpeed(est);
  if (method_.check_temporal) {
    for (int m = 0; m < kNumPairs; ++m) {
      const FactorVerdict v = est.moving_base_verdict[m];
      if ((v == FactorVerdict::kUsed || v == FactorVerdict::kDownWeighted) && epoch.moving_base[m].status == FixStatus::kFix) {
        baseline_memory_.Accept(m, epoch.moving_base[m].b_W, epoch.t_sec);
      }
    }
  }
  est.report.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return est;
}

}  // namespace adt::est
