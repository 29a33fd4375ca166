// Honest output covariance of the per-epoch estimate. The estimate keeps each method's weights
// (the paper's method stays the paper's); its covariance is that of the estimator under an error
// model of the measurements that knows what the weights ignore:
//  - CLAS (and reference RTK) errors are largely common to all antennas: a shared source, the
//    fraction of each fixed solution's variance set by EstimatorOptions::clas_shared_fraction*
//    (the common part cancels in heading and articulation, not in the control point);
//  - the six moving-base baselines carry four antennas' carrier errors: baseline (a, b) =
//    e_b - e_a (each antenna half of the pair's variance) plus a per-pair part;
//  - the rigid-length priors are exact (the layout is the truth's): no error, only weight.
// With the linearised estimator dx = H^-1 sum_f A_f e_f (A_f = rho'_f J_f^T, J_f whitened,
// H = sum rho'_f J_f^T J_f) the covariance is the sandwich H^-1 M H^-1 with
// M = sum_sources v_s v_s^T + sum_f (1 - shared_f) error_scale_f^2 A_f A_f^T,
// v_s = sum_f coef_(f,s) error_scale_f A_f. Sources: kClasCommon, kRtkCommon, kAntenna0 + i.
//
// Usage:
//   StateMatrix cov;
//   if (EstimateCovariance(problem, x, &cov)) use(cov);   // 12x12, m^2
#pragma once

#include "estimator/epoch_problem.h"

namespace adt::est {

inline constexpr int kSourceClasCommon = 0;
inline constexpr int kSourceRtkCommon = 1;
inline constexpr int kSourceAntenna0 = 2;  // + antenna index: its carrier error (moving base)
inline constexpr int kNumErrorSources = kSourceAntenna0 + kNumAntennas;

// Sets f's error model (the fields error_scale, source, source_coef of Factor): a position
// factor with shared fraction `shared` of its variance on `source`; a baseline with antenna
// fraction `antenna_fraction` on its two antennas' sources; a length prior exact.
// error_scale: the whitened error's sd when the factor's weight is not the reported covariance's
// (the fault search weights CLAS by its independent part: 1 / sqrt(1 - shared)).
void SetPositionErrorModel(int source, double shared, Factor* f, double error_scale = 1.0);
void SetBaselineErrorModel(double antenna_fraction, Factor* f);
void SetExactPrior(Factor* f);

// The sandwich covariance of x (relative coordinates; inactive antennas get zero blocks).
// False if the information matrix is singular.
bool EstimateCovariance(const EpochProblem& problem, const StateVector& x, StateMatrix* cov);

}  // namespace adt::est
