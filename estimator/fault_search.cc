#include "estimator/fault_search.h"

#include <cmath>
#include <limits>
#include <vector>

#include "estimator/consistency.h"

namespace adt::est {
namespace {

// One fault event: the factors it excludes and its prior.
struct Event {
  SlotMask slots{};
  double penalty = 0.0;  // -2 ln(p / (1 - p))
};

constexpr int kTrialIterations = 3;

double Penalty(double p) {
  p = std::min(std::max(p, 1e-12), 0.5);
  return -2.0 * std::log(p / (1.0 - p));
}

bool Any(const SlotMask& m) {
  for (bool b : m) {
    if (b) return true;
  }
  return false;
}

SlotMask Union(const SlotMask& a, const SlotMask& b) {
  SlotMask u{};
  for (int k = 0; k < kNumFactorSlots; ++k) u[k] = a[k] || b[k];
  return u;
}

}  // namespace

FaultPriors MakeFaultPriors(const adt::GnssEpoch& epoch, const MethodOptions& method) {
  FaultPriors p;
  for (int m = 0; m < kNumPairs; ++m) {
    const BaselineSolution& b = epoch.moving_base[m];
    double q = method.prior_pair_fault;
    if (b.ratio > 0.0 && b.ratio < method.prior_low_ratio) q *= method.prior_low_ratio_factor;
    if (b.num_satellites >= 0 && b.num_satellites <= method.prior_few_satellites) q *= method.prior_few_satellites_factor;
    if (std::isfinite(b.age_sec) && b.age_sec > 0.0) q *= method.prior_base_age_factor;
    p.pair[m] = std::min(q, 0.5);
  }
  for (int a = 0; a < kNumAntennas; ++a) {
    p.antenna[a] = method.prior_antenna_fault;
    const PositionSolution& c = epoch.clas[a];
    double q = method.prior_clas_fault;
    if (c.num_satellites >= 0 && c.num_satellites <= method.prior_few_satellites) q *= method.prior_few_satellites_factor;
    p.clas[a] = std::min(q, 0.5);
  }
  return p;
}

std::array<int, kNumAntennas> BaselineComponents(const EpochProblem& p, const SlotMask& excluded) {
  std::array<int, kNumAntennas> component = {0, 1, 2, 3};
  auto find = [&](int a) {
    while (component[a] != a) a = component[a];
    return a;
  };
  for (int k = 0; k < p.num_factors; ++k) {
    const Factor& f = p.factors[k];
    if (f.id.kind == FactorKind::kMovingBase && !excluded[SlotIndex(f.id)]) {
      component[find(f.variables[0])] = find(f.variables[1]);
    }
  }
  for (int i = 0; i < kNumAntennas; ++i) component[i] = find(i);
  return component;
}

void Restrict(const EpochProblem& full, const SlotMask& excluded, EpochProblem* out) {
  out->origin_W = full.origin_W;
  out->num_factors = 0;
  const std::array<int, kNumAntennas> component = BaselineComponents(full, excluded);
  std::array<bool, kNumAntennas> absolute{};
  for (int k = 0; k < full.num_factors; ++k) {
    const Factor& f = full.factors[k];
    if (excluded[SlotIndex(f.id)]) continue;
    if (f.id.kind == FactorKind::kClas || f.id.kind == FactorKind::kRtk) absolute[f.variables[0]] = true;
  }
  std::array<bool, kNumAntennas> component_absolute{};
  for (int i = 0; i < kNumAntennas; ++i) {
    if (absolute[i]) component_absolute[component[i]] = true;
  }
  for (int i = 0; i < kNumAntennas; ++i) out->active[i] = full.active[i] && component_absolute[component[i]];
  for (int k = 0; k < full.num_factors; ++k) {
    const Factor& f = full.factors[k];
    if (excluded[SlotIndex(f.id)]) continue;
    bool ok = true;
    for (int v = 0; v < f.num_variables; ++v) ok = ok && out->active[f.variables[v]];
    if (ok) out->Add(f);
  }
}

double Statistic(const EpochProblem& p, const StateVector& x, int* dof) {
  double t = 0.0;
  int dims = 0;
  for (int k = 0; k < p.num_factors; ++k) {
    t += p.factors[k].SquaredNorm(x);
    dims += p.factors[k].dim;
  }
  int active = 0;
  for (bool a : p.active) active += a;
  *dof = dims - 3 * active;
  return t;
}

bool MakeTemporalPrior(const std::array<Eigen::Vector3d, kNumAntennas>& p_pred, const StateMatrix& cov,
                       double sigma_m, TemporalPrior* prior) {
  // Differences to antenna 1: A = [-I I 0 0; -I 0 I 0; -I 0 0 I].
  Eigen::Matrix<double, 9, 12> a = Eigen::Matrix<double, 9, 12>::Zero();
  for (int i = 0; i < 3; ++i) {
    a.block<3, 3>(3 * i, 0) = -Eigen::Matrix3d::Identity();
    a.block<3, 3>(3 * i, 3 * (i + 1)) = Eigen::Matrix3d::Identity();
  }
  const StateMatrix c = cov + sigma_m * sigma_m * StateMatrix::Identity();
  prior->p_pred = p_pred;
  prior->llt.compute(a * c * a.transpose());
  prior->valid = c.allFinite() && prior->llt.info() == Eigen::Success;
  return prior->valid;
}

double TemporalStatistic(const TemporalPrior& prior, const StateVector& x) {
  Eigen::Matrix<double, 9, 1> r;
  for (int i = 0; i < 3; ++i) {
    r.segment<3>(3 * i) = (x.segment<3>(3 * (i + 1)) - x.segment<3>(0)) - (prior.p_pred[i + 1] - prior.p_pred[0]);
  }
  return r.dot(prior.llt.solve(r));
}

Eigen::Matrix3d PredictedBaselineCovariance(const TemporalPrior& prior, int base, int rover) {
  // p_rover - p_base = d_rover - d_base with d_i = p_i - p_1 (d_1 = 0).
  Eigen::Matrix<double, 3, 9> s = Eigen::Matrix<double, 3, 9>::Zero();
  if (rover > 0) s.block<3, 3>(0, 3 * (rover - 1)) += Eigen::Matrix3d::Identity();
  if (base > 0) s.block<3, 3>(0, 3 * (base - 1)) -= Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 9, 9> c = prior.llt.reconstructedMatrix();
  return s * c * s.transpose();
}

FaultSearchResult SearchFaults(const EpochProblem& full, const StateVector& x0, const FaultPriors& priors,
                               const ChiSquareTable& chi2, double cost_per_dim, const EstimatorOptions& options,
                               EpochProblem* chosen, StateVector* x, const TemporalPrior* temporal) {
  FaultSearchResult result;
  SlotMask present{};
  for (int k = 0; k < full.num_factors; ++k) present[SlotIndex(full.factors[k].id)] = true;
  bool all_active = true;
  for (bool a : full.active) all_active = all_active && a;
  const bool use_temporal = temporal != nullptr && temporal->valid && all_active;
  const double q_temporal = chi2.Quantile(9);

  // Hypotheses are scored after a few Newton steps from the no-fault solution (dropping factors
  // of a nearly linear problem moves the optimum in about one step); the chosen one is then
  // solved to convergence.
  EstimatorOptions trial_options = options;
  trial_options.max_iterations = std::min(options.max_iterations, kTrialIterations);
  // The no-fault solution; every hypothesis starts from it.
  EpochProblem trial;
  StateVector x_none = x0;
  SolveWith(options.solver, full, options, &x_none);
  ++result.solves;
  struct Trial {
    SlotMask excluded{};
    double score = 0.0;  // T + prior penalty + cost of the excluded dimensions (without D)
    double t = 0.0;
    int dof = 0;
    bool passes = false;  // T passes the chi-square test
    double d = 0.0;       // temporal statistic (0 without a prior)
    StateVector x;
  };
  std::array<std::vector<Trial>, 3> stages;  // none; single events; two events
  auto evaluate = [&](int stage, const SlotMask& excluded, double penalty) {
    Restrict(full, excluded, &trial);
    // A hypothesis may not leave an antenna undetermined that the epoch determines: the
    // fallback (CLAS only) keeps every antenna with a CLAS, so would be better.
    if (trial.active != full.active) return;
    StateVector xt = x_none;
    if (Any(excluded)) {
      // An antenna whose excluded baselines held it away restarts from its own CLAS (the
      // no-fault solution may sit on the wrong offset, far into the CLAS kernel's linear region).
      for (int k = 0; k < full.num_factors; ++k) {
        const Factor& f = full.factors[k];
        if (f.id.kind != FactorKind::kMovingBase || !excluded[SlotIndex(f.id)]) continue;
        for (int v = 0; v < 2; ++v) {
          const int a = f.variables[v];
          const int c = full.Find(FactorId{FactorKind::kClas, a});
          if (c >= 0 && !excluded[SlotIndex(FactorId{FactorKind::kClas, a})]) xt.segment<3>(3 * a) = full.factors[c].z;
        }
      }
      SolveWith(options.solver, trial, trial_options, &xt);
      ++result.solves;
    }
    if (!xt.allFinite()) return;
    Trial tr;
    tr.excluded = excluded;
    tr.t = Statistic(trial, xt, &tr.dof);
    tr.passes = tr.dof <= 0 || tr.t <= chi2.Quantile(tr.dof);
    // Each excluded dimension costs search_cost_per_dim: without it dropping more (correct)
    // factors would always lower T (an outlier's density is flat, an inlier's is not).
    int excluded_dims = 0;
    for (int k = 0; k < full.num_factors; ++k) excluded_dims += excluded[SlotIndex(full.factors[k].id)] ? full.factors[k].dim : 0;
    tr.score = tr.t + penalty + cost_per_dim * excluded_dims;
    tr.d = use_temporal ? TemporalStatistic(*temporal, xt) : 0.0;
    tr.x = xt;
    stages[stage].push_back(tr);
  };
  std::vector<Event> events;
  auto add_event = [&](SlotMask slots, double p) {
    for (int k = 0; k < kNumFactorSlots; ++k) slots[k] = slots[k] && present[k];
    if (Any(slots)) events.push_back(Event{slots, Penalty(p)});
  };
  bool ran1 = false, ran2 = false;
  auto run_stage1 = [&]() {
    if (ran1) return;
    ran1 = true;
    for (int m = 0; m < kNumPairs; ++m) {
      SlotMask s{};
      s[SlotIndex(FactorId{FactorKind::kMovingBase, m})] = true;
      add_event(s, priors.pair[m]);
    }
    for (int a = 0; a < kNumAntennas; ++a) {
      SlotMask s{};
      for (int m = 0; m < kNumPairs; ++m) {
        if (kPairs[m].base == a || kPairs[m].rover == a) s[SlotIndex(FactorId{FactorKind::kMovingBase, m})] = true;
      }
      add_event(s, priors.antenna[a]);
    }
    for (int i = 0; i < kNumAntennas; ++i) {
      SlotMask s{};
      s[SlotIndex(FactorId{FactorKind::kClas, i})] = true;
      add_event(s, priors.clas[i]);
    }
    for (const Event& e : events) evaluate(1, e.slots, e.penalty);
    // Two of one antenna's three pairs (a stale base hits the pairs that used the old epoch):
    // single events too, with the two pairs' priors, so they compete with the whole antenna.
    for (int a = 0; a < kNumAntennas; ++a) {
      for (int m1 = 0; m1 < kNumPairs; ++m1) {
        for (int m2 = m1 + 1; m2 < kNumPairs; ++m2) {
          const bool through = (kPairs[m1].base == a || kPairs[m1].rover == a) && (kPairs[m2].base == a || kPairs[m2].rover == a);
          if (!through) continue;
          const int s1 = SlotIndex(FactorId{FactorKind::kMovingBase, m1}), s2 = SlotIndex(FactorId{FactorKind::kMovingBase, m2});
          if (!present[s1] || !present[s2]) continue;
          SlotMask s{};
          s[s1] = s[s2] = true;
          evaluate(1, s, Penalty(priors.pair[m1]) + Penalty(priors.pair[m2]));
        }
      }
    }
  };
  auto run_stage2 = [&]() {
    if (ran2) return;
    ran2 = true;
    for (std::size_t a = 0; a < events.size(); ++a) {
      for (std::size_t b = a + 1; b < events.size(); ++b) {
        const SlotMask u = Union(events[a].slots, events[b].slots);
        if (u == events[a].slots || u == events[b].slots) continue;  // one event already says it
        evaluate(2, u, events[a].penalty + events[b].penalty);
      }
    }
  };
  // The best trial of a stage that passes T (and D <= d_max, with D in the score, when
  // temporal); nullptr if none.
  auto pick = [&](int stage, bool with_temporal, double d_max) -> const Trial* {
    const Trial* best = nullptr;
    double best_score = std::numeric_limits<double>::infinity();
    for (const Trial& tr : stages[stage]) {
      if (!tr.passes || (with_temporal && tr.d > d_max)) continue;
      const double score = tr.score + (with_temporal ? tr.d : 0.0);
      if (score < best_score) {
        best_score = score;
        best = &tr;
      }
    }
    return best;
  };

  evaluate(0, SlotMask{}, 0.0);
  const Trial* none = stages[0].empty() ? nullptr : &stages[0][0];
  const Trial* best = nullptr;
  if (use_temporal) {
    result.temporal = true;
    // With the prediction: stages in order, each hypothesis passing both tests.
    best = pick(0, true, q_temporal);
    if (best == nullptr) {
      run_stage1();
      result.stage = 1;
      best = pick(1, true, q_temporal);
    }
    if (best == nullptr) {
      run_stage2();
      result.stage = 2;
      best = pick(2, true, q_temporal);
    }
    // None passes D: one that lowers D by more than its quantile still beats the prediction-free
    // choice (the prediction explains the change); else the prediction is stale.
    if (best == nullptr && none != nullptr) {
      const double d_max = none->d - q_temporal;
      for (int stage = 1; stage <= 2 && best == nullptr; ++stage) {
        best = pick(stage, true, d_max);
        if (best != nullptr) result.stage = stage;
      }
    }
    if (best == nullptr) result.temporal = false;
  }
  if (best == nullptr) {
    // Without the prediction: the first stage with a passing hypothesis, best score.
    for (int stage = 0; stage <= 2 && best == nullptr; ++stage) {
      if (stage == 1) run_stage1();
      if (stage == 2) run_stage2();
      result.stage = stage;
      best = pick(stage, false, 0.0);
    }
  }
  if (best == nullptr) {
    // Nothing consistent: keep the absolute factors (and the exact length priors) only.
    result.stage = 3;
    result.degraded = true;
    SlotMask all_baselines{};
    for (int m = 0; m < kNumPairs; ++m) {
      all_baselines[SlotIndex(FactorId{FactorKind::kMovingBase, m})] = present[SlotIndex(FactorId{FactorKind::kMovingBase, m})];
    }
    Restrict(full, all_baselines, chosen);
    *x = x_none;
    SolveWith(options.solver, *chosen, options, x);
    ++result.solves;
    result.excluded = all_baselines;
    result.statistic = Statistic(*chosen, *x, &result.dof);
    result.temporal_statistic = use_temporal ? TemporalStatistic(*temporal, *x) : 0.0;
    return result;
  }
  Restrict(full, best->excluded, chosen);
  *x = best->x;
  if (Any(best->excluded)) {
    SolveWith(options.solver, *chosen, options, x);
    ++result.solves;
  }
  result.excluded = best->excluded;
  result.statistic = best->t;
  result.dof = best->dof;
  result.temporal_statistic = best->d;
  return result;
}

}  // namespace adt::est
