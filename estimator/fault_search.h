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
// Usage:
//   FaultPriors priors = MakeFaultPriors(epoch, method);
//   FaultSearchResult r = SearchFaults(problem, x0, priors, ChiSquareTable(1e-4), 4.0, options, &chosen, &x);
//   // chosen = problem without r.excluded factors, x its solution
#pragma once

#include <array>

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

struct FaultSearchResult {
  SlotMask excluded{};     // factors the chosen hypothesis drops
  bool degraded = false;   // nothing passed: all baselines dropped
  int stage = 0;           // 0 none, 1 single event, 2 two events, 3 fallback
  int solves = 0;
  double statistic = 0.0;  // T of the chosen set
  int dof = 0;
};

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
                               EpochProblem* chosen, StateVector* x);

}  // namespace adt::est
