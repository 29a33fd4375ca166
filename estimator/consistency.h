// Wrong-fix defences that need no solve: geometric and temporal consistency of the fixed
// moving-base baselines against what the truck guarantees, and the chi-square
// quantiles every defence uses. EpochEstimator runs CheckBaselines before its solve when a
// method enables any check (MethodOptions::check_*), and the chi-square gate after it.
//
// A receiver reports a wrong fix as fixed with a small covariance, so the reported covariance is
// no help; the geometry is: the rigid pairs 1-2 and 3-4 have the layout's length, the six
// baselines among four antennas close four triangles (three independent), and the rear antennas
// keep their distance to the articulation joint whatever the hinge and oscillation angles.
//
// Usage:
//   BaselineCandidates c;                    // which pairs are fixed and well-formed this epoch
//   c.present[m] = true; c.b_W[m] = ...; c.cov_W[m] = ...;
//   TemporalReference memory;                // kept by the caller across epochs
//   BaselineCheck r = CheckBaselines(c, layout, method, &memory, t_sec);
//   if (r.reason[m] != RejectReason::kNone) exclude pair m;
//   memory.Accept(m, b_W, t_sec);            // after the solve, for each pair that was used
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>

#include "core/antenna_layout.h"
#include "core/types.h"
#include "estimator/estimator_options.h"

namespace adt::est {

// Upper-tail chi-square quantile: P(X > q) = false_alarm for X ~ chi2(dof), dof 1 or 3
// (closed-form CDFs inverted by bisection to 1e-12 relative).
double ChiSquareUpperQuantile(int dof, double false_alarm);
// P(X > s) for X ~ chi2(dof), dof 1 or 3.
double ChiSquareUpperTail(int dof, double s);
// The same for any dof >= 1 (closed-form regularised upper incomplete gamma of half-integer
// order) and its inverse by bisection (~200 evaluations: tabulate it, ChiSquareTable).
double ChiSquareUpperTailAnyDof(int dof, double s);
double ChiSquareUpperQuantileAnyDof(int dof, double false_alarm);

// Upper quantiles for dof 0 .. kMaxDof at one false-alarm probability (dof <= 0: 0).
struct ChiSquareTable {
  static constexpr int kMaxDof = 64;
  explicit ChiSquareTable(double false_alarm = 1e-4);
  double Quantile(int dof) const;
  std::array<double, kMaxDof + 1> q{};
};

// Why a factor was excluded: the one reason list of core/types.h (estimates.csv, metrics.json).
using RejectReason = adt::FactorReason;

struct BaselineCandidates {
  BaselineCandidates() {
    b_W.fill(Eigen::Vector3d::Zero());
    cov_W.fill(Eigen::Matrix3d::Identity());
  }
  std::array<bool, kNumPairs> present{};  // fixed, finite, covariance positive definite
  std::array<Eigen::Vector3d, kNumPairs> b_W;
  std::array<Eigen::Matrix3d, kNumPairs> cov_W;
};

// Last accepted baseline of each pair (the only state a defence keeps across epochs).
class TemporalReference {
 public:
  void Accept(int pair, const Eigen::Vector3d& b_W, double t_sec) {
    b_W_[pair] = b_W;
    t_sec_[pair] = t_sec;
    valid_[pair] = true;
  }
  bool Get(int pair, Eigen::Vector3d* b_W, double* t_sec) const {
    if (!valid_[pair]) return false;
    *b_W = b_W_[pair];
    *t_sec = t_sec_[pair];
    return true;
  }

 private:
  std::array<Eigen::Vector3d, kNumPairs> b_W_{};
  std::array<double, kNumPairs> t_sec_{};
  std::array<bool, kNumPairs> valid_{};
};

struct BaselineCheck {
  std::array<RejectReason, kNumPairs> reason{};  // kNone = passed or not tested
  int triangles_tested = 0;
  int triangles_failed = 0;  // before any exclusion
};

// Runs the checks `method` enables on the present baselines, in the order length, loop closure,
// hinge radius, temporal (a baseline rejected by one check is not used by the later ones).
// `memory` may be null (no temporal check).
BaselineCheck CheckBaselines(const BaselineCandidates& candidates, const adt::AntennaLayout& layout,
                             const MethodOptions& method, const TemporalReference* memory, double t_sec);

}  // namespace adt::est
