// EpochEstimator: the paper's per-epoch factor graph (Suzuki et al., ION GNSS+ 2024, Sec.
// "Factor Graph Optimization") for one method. Unknowns are the four antenna positions of the
// current epoch; no past epochs enter the cost. Factors, each only if the method uses it:
//   - absolute position per antenna (CLAS and/or reference-station RTK), status float or fix,
//     whitened by the reported covariance, robust kernel in sigmas (default Huber 2.8);
//   - moving-base baseline x_rover - x_base - b_m per pair, status fix only;
//   - baseline length |x2 - x1| = L12, |x4 - x3| = L34 from the AntennaLayout, sigma from options.
// From the solution: heading, articulation and control point by their one definition in
// core/truck_state.h (the yaw of each section's x axis through the layout's lever arms; for
// antennas on the centreline exactly the paper's theta12 and theta12 - theta34). Covariances are
// propagated to first order from the solution covariance (rho'-weighted Gauss-Newton information).
//
// Bad data never crashes and never passes silently: a measurement with a non-finite value, a
// covariance that is not finite, not symmetric, not positive definite or outside
// [min_sigma_m, max_sigma_m]^2 is rejected (verdict kRejected) and the epoch is solved without it.
// Observability: an antenna is estimated only if it has an absolute factor or is joined to one
// through fixed moving-base baselines; heading needs antennas 1 and 2, articulation and the
// control point need all four. Anything not determined has its *_valid flag false and value NaN.
//
// Usage:
//   adt::est::EpochEstimator proposed(adt::est::ProposedMethod(), options, layout);
//   for (const adt::GnssEpoch& epoch : epochs) {
//     adt::StateEstimate e = proposed.Solve(epoch);
//     if (e.heading_valid) use(e.heading_rad, e.heading_var_rad2);
//   }
// Solve keeps the previous epoch's solution only as an initial guess fallback, and, for a method
// with check_temporal, the last accepted baseline of each pair (consistency.h).
//
// Defences (MethodOptions::check_*, chi2_gate): the consistency checks run on the fixed
// baselines before the solve, the gate after it (re-solving without the worst factor). Each
// exclusion shows as kRejected in the estimate's verdicts; last_defence_report() says why.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "core/antenna_layout.h"
#include "core/types.h"
#include "estimator/consistency.h"
#include "estimator/epoch_problem.h"
#include "estimator/estimator_options.h"
#include "estimator/fault_search.h"

namespace adt::est {

// Factors a caller excludes from an epoch (e.g. a chi-square gate or a baseline-loop check that
// ran after a first solve); each excluded factor that was present gets kRejected.
struct FactorMask {
  std::array<bool, kNumAntennas> clas{};
  std::array<bool, kNumAntennas> rtk{};
  std::array<bool, kNumPairs> moving_base{};
  std::array<bool, 2> length{};  // pairs 1-2 and 3-4
  bool hinge = false;

  bool Has(FactorId id) const { return const_cast<FactorMask*>(this)->Slot(id); }
  void Set(FactorId id, bool excluded = true) { Slot(id) = excluded; }

 private:
  bool& Slot(FactorId id) {
    switch (id.kind) {
      case FactorKind::kClas: return clas[id.index];
      case FactorKind::kRtk: return rtk[id.index];
      case FactorKind::kMovingBase: return moving_base[id.index];
      case FactorKind::kHinge: return hinge;
      case FactorKind::kLength: break;
    }
    return length[id.index];
  }
};

// Why each factor of the last solved epoch was excluded (kNone: not excluded).
struct DefenceReport {
  std::array<RejectReason, kNumAntennas> clas{};
  std::array<RejectReason, kNumAntennas> rtk{};
  std::array<RejectReason, kNumPairs> moving_base{};
  int gate_resolves = 0;      // re-solves after a gate exclusion
  // Reason of a CLAS, RTK or moving-base factor (length and hinge: kNone, only a caller masks them).
  RejectReason Get(FactorId id) const {
    switch (id.kind) {
      case FactorKind::kClas: return clas[id.index];
      case FactorKind::kRtk: return rtk[id.index];
      case FactorKind::kMovingBase: return moving_base[id.index];
      case FactorKind::kLength:
      case FactorKind::kHinge: break;
    }
    return RejectReason::kNone;
  }
  void Set(FactorId id, RejectReason reason) {
    if (id.kind == FactorKind::kClas) clas[id.index] = reason;
    if (id.kind == FactorKind::kRtk) rtk[id.index] = reason;
    if (id.kind == FactorKind::kMovingBase) moving_base[id.index] = reason;
  }
  int triangles_tested = 0;   // loop closures tested / failed before exclusions
  int triangles_failed = 0;
};

class EpochEstimator {
 public:
  // `method` and `options` must be valid (IsValid), `layout` too; they are copied.
  EpochEstimator(const MethodOptions& method, const EstimatorOptions& options, const adt::AntennaLayout& layout);

  // Estimates one epoch. `excluded` (optional) removes factors before the solve.
  adt::StateEstimate Solve(const adt::GnssEpoch& epoch, const FactorMask* excluded = nullptr);
  const std::string& name() const { return method_.name; }
  const DefenceReport& last_defence_report() const { return defence_; }
  // What the fault search chose at the last epoch (methods with fault_search).
  const FaultSearchResult& last_search() const { return last_search_; }

  // The problem Solve would minimise for `epoch` (measurements relative to problem->origin_W)
  // and its initial guess; verdicts for refused or absent factors are written to *estimate.
  // Exposed for tests, the benchmark and later robustness defences (gating, re-solves).
  // Returns false if no antenna is determined. keep_unanchored (the smoothers, whose states are
  // anchored by the epochs around): baselines and lengths also where no absolute factor reaches
  // their antennas (a CLAS outage), every antenna active; then true whenever a factor exists.
  bool BuildProblem(const adt::GnssEpoch& epoch, EpochProblem* problem, StateVector* x0,
                    adt::StateEstimate* estimate, const FactorMask* excluded = nullptr,
                    bool keep_unanchored = false) const;
  // Fills positions, heading, articulation, control point, covariances and verdicts of *estimate
  // from the solution x (relative to problem.origin_W).
  // `cov` (optional): the solution covariance it used (12x12, m^2; identity if singular).
  void Evaluate(const EpochProblem& problem, const StateVector& x, adt::StateEstimate* estimate,
                StateMatrix* cov = nullptr) const;

 private:
  // One build + solve + evaluate with `mask`; false if nothing could be solved (est filled NaN).
  bool SolveMasked(const adt::GnssEpoch& epoch, const FactorMask& mask, EpochProblem* problem, StateVector* x,
                   adt::StateEstimate* est) const;
  // The fault-hypothesis search (method_.fault_search) in place of SolveMasked.
  bool SolveSearch(const adt::GnssEpoch& epoch, const FactorMask& mask, EpochProblem* problem, StateVector* x,
                   adt::StateEstimate* est);
  // The pre-solve consistency checks; adds their exclusions to *mask and defence_.
  void RunConsistencyChecks(const adt::GnssEpoch& epoch, FactorMask* mask);
  // One gate step on the solved problem: excludes the worst factor beyond the threshold.
  bool GateOnce(const EpochProblem& problem, const StateVector& x, FactorMask* mask);

  MethodOptions method_;
  EstimatorOptions options_;
  adt::AntennaLayout layout_;
  std::array<Eigen::Vector3d, kNumAntennas> p_AJ_S_;  // B_i = -p_JA(i), in the section frame
  double alpha12_rad_ = 0.0;  // in-section azimuth of 1 -> 2 and 3 -> 4
  double alpha34_rad_ = 0.0;
  double epsilon12_rad_ = 0.0;  // in-section elevation of 1 -> 2 and 3 -> 4
  double epsilon34_rad_ = 0.0;
  // Initial-guess fallback: the last epoch's valid antenna positions.
  std::array<Eigen::Vector3d, kNumAntennas> previous_p_WA_W_{};
  std::array<bool, kNumAntennas> previous_valid_{};
  TemporalReference baseline_memory_;
  // CLAS shared fraction of the error model at the speed measured so far.
  double ClasSharedFraction() const;
  double SearchSharedFraction() const;
  ChiSquareTable search_chi2_;
  FaultSearchResult last_search_;
  void UpdateSpeed(const adt::StateEstimate& est);
  double speed_mps_ = std::numeric_limits<double>::quiet_NaN();
  bool speed_anchor_valid_ = false;
  double speed_anchor_t_sec_ = 0.0;
  Eigen::Vector3d speed_anchor_p_W_ = Eigen::Vector3d::Zero();
  DefenceReport defence_;
  // Temporal memory of the fault search: the last two chosen solutions with all four antennas
  // (world positions, time, covariance), newest last.
  struct ChosenSolution {
    bool valid = false;
    double t_sec = 0.0;
    std::array<Eigen::Vector3d, kNumAntennas> p_WA_W{};
    StateMatrix cov = StateMatrix::Identity();
    // Antennas its baselines tied together (BaselineComponents): where two were not, their
    // relative position is CLAS's, and an offset taken against it re-uses that CLAS error.
    std::array<int, kNumAntennas> component = {0, 1, 2, 3};
  };
  std::array<ChosenSolution, 2> chosen_history_{};
  // Held faults: a measurement the search excluded for an offset beyond its test stays excluded
  // while it keeps being nearer that offset than none (method_.search_hold).
  struct HeldFault {
    bool active = false;
    Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();  // measurement - solution when excluded
    double t_last_sec = 0.0;
    int release_count = 0;  // consecutive epochs nearer no offset
    // A baseline's offset against the geometry predicted at the onset (for the compensation;
    // the hold itself keeps offset_W, against the solution it is compared with).
    bool offset_predicted = false;
    Eigen::Vector3d predicted_offset_W = Eigen::Vector3d::Zero();
    // Its covariance (m^2): the prediction's, as uncertain as the solutions it came from.
    Eigen::Matrix3d predicted_offset_cov_W = Eigen::Matrix3d::Zero();
  };
  std::array<HeldFault, kNumFactorSlots> held_{};
  void UpdateHeldFaults(const adt::GnssEpoch& epoch, const EpochProblem& full, const StateVector& x,
                        const FaultSearchResult& r, const SlotMask& held_now, const adt::StateEstimate& est,
                        const TemporalPrior* temporal);
  // Puts held baseline faults back corrected by their held offset (method_.search_hold_compensation)
  // when the corrected set passes the test and the prediction; sets compensated[m] for those.
  void CompensateHeldFaults(const adt::GnssEpoch& epoch, const SlotMask& held_now, const TemporalPrior* temporal,
                            EpochProblem* problem, StateVector* x, std::array<bool, kNumPairs>* compensated) const;
  // Trajectory of each antenna as a base, for the stale-base compensation: its positions when
  // its baselines were used as measured, and, while they are stale, where the rovers put it
  // (x_rover - b) at the time the base data is from. Neither depends on a compensated solution,
  // so an error of the compensation does not feed back into the next one.
  struct TrackPoint {
    double t_sec = 0.0;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  };
  static constexpr int kTrackLength = 40;  // 2 s at 20 Hz (RTKLIB base ages seen: 0.1-1.0 s)
  struct BaseTrack {
    std::array<TrackPoint, kTrackLength> points{};
    int size = 0;
    double fitted_age_sec = -1.0;  // age fitted at the onset of an unreported stale base (< 0: none)
    // (set by CompensateStaleBases, which is otherwise const)
    void Push(double t_sec, const Eigen::Vector3d& p_W);
  };
  std::array<BaseTrack, kNumAntennas> base_track_{};
  // Puts the dropped baselines of a base back, corrected by the base's displacement over the
  // base age, when the corrected problem passes the test; sets compensated[m] (and the age
  // used per antenna) for those.
  void CompensateStaleBases(const adt::GnssEpoch& epoch, const FactorMask& mask, EpochProblem* problem,
                            StateVector* x, std::array<bool, kNumPairs>* compensated,
                            std::array<double, kNumAntennas>* age_used);  // may set a track's fitted age
  void UpdateBaseTracks(const adt::GnssEpoch& epoch, const FactorMask& mask, const EpochProblem& problem,
                        const adt::StateEstimate& est, const std::array<bool, kNumPairs>& compensated,
                        const std::array<double, kNumAntennas>& age_used);
  // The prediction for time t_sec relative to origin_W; false if the history is too old.
  bool PredictGeometry(double t_sec, const Eigen::Vector3d& origin_W, TemporalPrior* prior) const;
};

}  // namespace adt::est
