// Antenna-centric fault-hypothesis search: which measurements of an epoch are wrong fixes.
// A receiver reports a wrong fix as fixed with a small covariance, and a stale base or a slip
// at one antenna shifts every baseline through it alike (loops through them still close), so
// the search enumerates fault hypotheses over whole events instead of single residuals:
//   none; one pair; one antenna's baselines (the three pairs through it); one CLAS antenna;
//   and pairs of these events,
// solves each (warm-started from the no-fault solution; 12 unknowns), and scores it by a
// penalised likelihood: the chi-square statistic T of the kept factors (whitened by the search
// weights, which carry the honest CLAS independent part) plus, per excluded event,
// -2 ln(p / (1 - p)) with p the event's prior (from status, ratio, ns and base age where
// reported; a CLAS event is the least likely, so a CLAS is dropped only when the data demand
// it), plus a cost per excluded dimension (an inlier explains its residual, an outlier does
// not: without it, dropping more factors would always lower T). Two of one antenna's pairs (a
// stale base hits the pairs that used the old epoch) count as single events. The stages run in order (none, singles, pairs) and stop at the first stage with a
// hypothesis whose T passes the chi-square test at search_false_alarm; within it the best score
// wins. If nothing passes, every baseline is dropped and the result is flagged degraded.
//
// Temporal memory (optional TemporalPrior): the relative geometry predicted from the last
// chosen solutions. Its statistic D (9 dof: antennas 2-4 relative to antenna 1) must pass too,
// and enters the score. A single epoch cannot tell a wrong CLAS across a rigid pair from three
// wrong baselines of that antenna (both move one antenna against the rest); the onset can: the
// hypothesis that keeps the wrong measurement jumps away from the prediction. When no
// hypothesis of stages 1-2 passes both tests, one that lowers D by more than its 9-dof quantile
// below the no-fault one is taken (the prediction is the better evidence); otherwise the
// prediction is taken as stale and the search decides without it.
//
// Usage:
//   FaultPriors priors = MakeFaultPriors(epoch, method);
//   FaultSearchResult r = SearchFaults(problem, x0, priors, ChiSquareTable(1e-4), 4.0, options, &chosen, &x);
//   // chosen = problem without r.excluded factors, x its solution
#pragma once

#include <array>

#include <Eigen/Cholesky>

#include "core/types.h"
#include "estimator/consistency.h"
#include "estimator/epoch_problem.h"
#include "estimator/estimator_options.h"

namespace adt::est {

using SlotMask = std::array<bool, kNumFactorSlots>;  // indexed by SlotIndex(FactorId)

struct FaultPriors {
  std::array<double, kNumPairs> pair{};       // probability that pair m is a wrong fix
  std::array<double, kNumAntennas> antenna{};  // that every baseline through antenna a is
  std::array<double, kNumAntennas> clas{};     // that CLAS antenna i is
};
// Priors of this epoch's measurements from what the receivers report (ratio, ns, base age).
FaultPriors MakeFaultPriors(const adt::GnssEpoch& epoch, const MethodOptions& method);

// The relative geometry predicted for this epoch from earlier chosen solutions.
struct TemporalPrior {
  bool valid = false;
  // Predicted antenna positions (any common offset: only differences to antenna 1 are used).
  std::array<Eigen::Vector3d, kNumAntennas> p_pred{};
  // Cholesky factor of the covariance of the 9 differences (p_i - p_1, i = 2..4) of the prediction.
  Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt;
};
// The prior from the covariance `cov` (12x12, m^2) of the predicted positions plus sigma_m^2 per
// antenna; false (prior invalid) if that covariance is not positive definite.
bool MakeTemporalPrior(const std::array<Eigen::Vector3d, kNumAntennas>& p_pred, const StateMatrix& cov,
                       double sigma_m, TemporalPrior* prior);
// D of the solution x (all four antennas active) against the prior.
double TemporalStatistic(const TemporalPrior& prior, const StateVector& x);
// Covariance (m^2) of the predicted baseline p_rover - p_base: what an offset taken against the
// prediction is uncertain by.
Eigen::Matrix3d PredictedBaselineCovariance(const TemporalPrior& prior, int base, int rover);

struct FaultSearchResult {
  SlotMask excluded{};     // factors the chosen hypothesis drops
  bool degraded = false;   // nothing passed: all baselines dropped
  int stage = 0;           // 0 none, 1 single event, 2 two events, 3 fallback
  int solves = 0;
  double statistic = 0.0;  // T of the chosen set
  int dof = 0;
  bool temporal = false;          // a temporal prior took part in the decision
  double temporal_statistic = 0;  // its D at the chosen solution (0 without one)
};

// Each antenna's component label in the graph of the moving-base factors of `p` not in
// `excluded`: antennas the baselines tie together share one (only equality is meaningful).
std::array<int, kNumAntennas> BaselineComponents(const EpochProblem& p, const SlotMask& excluded = SlotMask{});

// The factors of `full` without `excluded`, with antennas no longer tied to an absolute factor
// made inactive (and the factors touching them dropped).
void Restrict(const EpochProblem& full, const SlotMask& excluded, EpochProblem* out);

// Chi-square statistic (sum of squared whitened norms) and degrees of freedom of a solved problem.
double Statistic(const EpochProblem& problem, const StateVector& x, int* dof);

// Runs the search on `full` (the epoch's problem with every factor) from x0; writes the chosen
// problem and its solution.
// `chi2`: quantiles at the method's search_false_alarm; cost_per_dim: the method's
// search_cost_per_dim.
FaultSearchResult SearchFaults(const EpochProblem& full, const StateVector& x0, const FaultPriors& priors,
                               const ChiSquareTable& chi2, double cost_per_dim, const EstimatorOptions& options,
                               EpochProblem* chosen, StateVector* x, const TemporalPrior* temporal = nullptr);

}  // namespace adt::est
