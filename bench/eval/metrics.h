// Accuracy metrics of a run: how far each method's estimates are from the truth (and from the
// rtk_reference method, the paper's procedure for its kinematic test), how often each quantity
// was available, whether the reported covariances are honest (NEES), and how good the inputs
// were (fix/float/none rates of CLAS, moving-base and reference RTK).
//
// Error conventions (estimate minus reference):
//  - heading and articulation: WrapToPi(estimate - truth), reported in degrees, so an estimate of
//    +179.9 deg against a truth of -179.9 deg is an error of -0.2 deg, not 359.8 deg;
//  - control point: p_WC_W(estimate) - p_WC_W(truth) per axis E/N/U (m), plus the horizontal
//    and 3-D norms (whose "mean" is the mean distance).
// A quantity enters the statistics only at epochs where the estimate flags it valid (and, for
// comparisons against rtk_reference, where the reference flags it valid too). Availability is
// the percentage of all epochs at which it was valid.
//
// NEES (normalised estimation error squared) per epoch: e^2 / var for heading and articulation
// (1 degree of freedom), e^T P^-1 e for the control point (3 degrees of freedom), against truth
// only. Honest covariances give a mean NEES equal to the degrees of freedom and about 95% of the
// epochs inside the chi-square 95% bound (3.841 for 1 dof, 7.815 for 3 dof); a covariance 2x too
// small in sigma gives a mean NEES of 4x the dof. Epochs with a non-positive variance (or a
// covariance that is not positive definite) are counted as `no_covariance` and excluded.
//
// Memory: per method and quantity one double per epoch is kept (the percentiles need the whole
// sample); a 60-minute 20 Hz run with three methods holds about 10 MB. Samples are not stored.
//
// Usage:
//   eval::MetricsAccumulator acc({"clas_only", "proposed", "rtk_reference"});
//   for (each epoch i) acc.Add(truth[i], gnss[i], {est_clas[i], est_prop[i], est_rtk[i]});
//   eval::Metrics m = acc.Finish();
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "bench/eval/road_metrics.h"
#include "core/stats.h"
#include "core/types.h"

namespace adt::eval {

inline constexpr std::string_view kReferenceMethod = "rtk_reference";
inline constexpr double kChiSquare95Dof1 = 3.8414588206941236;
inline constexpr double kChiSquare95Dof3 = 7.8147279032511765;

// Statistics of one error quantity.
struct QuantityMetrics {
  SampleStats stats;               // of the signed errors at the epochs where the quantity was valid
  double p95_abs = 0.0;            // 95th percentile of |error| (what "95% of the time within" means)
  std::size_t epochs = 0;          // epochs seen
  double availability_pct = 0.0;   // 100 * stats.count / epochs (0 if no epochs)
};

struct NeesMetrics {
  int dof = 1;
  std::size_t count = 0;          // epochs with a valid estimate and a usable covariance
  std::size_t no_covariance = 0;  // valid epochs whose covariance was not positive (definite)
  double mean = 0.0;              // mean NEES; honest covariances give `dof`
  double bound_95 = 0.0;          // chi-square 95% quantile for `dof`
  double inside_95_pct = 0.0;     // % of `count` epochs with NEES <= bound_95; honest: ~95
};

// Errors of one method against one reference (truth, or the rtk_reference method).
struct MethodMetrics {
  std::string method;
  std::string reference;  // "truth" or the reference method's name
  QuantityMetrics heading_deg;
  QuantityMetrics articulation_deg;
  QuantityMetrics east_m;
  QuantityMetrics north_m;
  QuantityMetrics up_m;
  QuantityMetrics horizontal_m;
  QuantityMetrics position_3d_m;
  // Filled against truth only (count 0 against rtk_reference).
  NeesMetrics heading_nees;
  NeesMetrics articulation_nees;
  NeesMetrics control_point_nees;
  // Factor-epochs per reason (FactorReason, indexed by its value; kNone counts nothing) and
  // epochs flagged degraded. Against truth only.
  std::array<std::size_t, kNumFactorReasons> factor_reasons{};
  std::size_t degraded_epochs = 0;
};

// Share of epochs in each status of one input (or of several pooled).
struct StatusRates {
  std::size_t count = 0;  // epochs (times inputs, when pooled)
  double none_pct = 0.0;
  double single_pct = 0.0;
  double float_pct = 0.0;
  double fix_pct = 0.0;
};

struct InputRates {
  std::array<StatusRates, kNumAntennas> clas{};        // per antenna
  StatusRates clas_all;                                // all antennas pooled
  std::array<StatusRates, kNumPairs> moving_base{};    // per pair, kPairs order
  StatusRates moving_base_all;
  std::array<StatusRates, kNumAntennas> rtk{};
  StatusRates rtk_all;
};

struct Metrics {
  std::size_t epochs = 0;
  std::vector<std::string> methods;          // as given to the accumulator
  std::vector<MethodMetrics> vs_truth;       // one per method, same order
  // One per method other than rtk_reference, same order; empty if rtk_reference is not a method.
  std::vector<MethodMetrics> vs_reference;
  InputRates inputs;
  RoadMetrics road;  // what the truck did on the road (epochs 0: not computed)
};

// Index of `method` in metrics.vs_truth / vs_reference, or -1.
int FindMethod(const std::vector<MethodMetrics>& list, std::string_view method);

class MetricsAccumulator {
 public:
  // `methods`: names of the methods, in the order Add() receives their estimates; distinct.
  explicit MetricsAccumulator(std::vector<std::string> methods);

  // One epoch. `per_method[k]` is method k's estimate; its size must equal the number of methods
  // (ADT_CHECK). Throws InputError if an estimate's t_sec differs from truth.t_sec by more than
  // 1 microsecond (misaligned files).
  void Add(const TruthSample& truth, const GnssEpoch& gnss, const std::vector<StateEstimate>& per_method);

  Metrics Finish() const;

 private:
  struct ErrorSeries {
    std::array<std::vector<double>, 7> values;  // heading, articulation, e, n, u, horizontal, 3-D
  };
  struct NeesSum {
    std::size_t count = 0;
    std::size_t no_covariance = 0;
    double sum = 0.0;
    std::size_t inside = 0;
  };
  struct StatusCount {
    std::array<std::size_t, 4> by_status{};  // indexed by FixStatus
  };

  void AddErrors(const StateEstimate& estimate, bool heading_valid, double heading_ref_rad,
                 bool articulation_valid, double articulation_ref_rad, bool position_valid,
                 const Eigen::Vector3d& p_ref_W, ErrorSeries* series);
  static MethodMetrics Summarise(const ErrorSeries& series, std::size_t epochs);

  std::vector<std::string> methods_;
  int reference_index_ = -1;
  std::size_t epochs_ = 0;
  std::vector<ErrorSeries> vs_truth_;
  std::vector<ErrorSeries> vs_reference_;  // indexed like methods_ (the reference's own is unused)
  std::vector<std::array<NeesSum, 3>> nees_;
  std::vector<std::array<std::size_t, kNumFactorReasons>> reasons_;
  std::vector<std::size_t> degraded_;
  std::array<StatusCount, kNumAntennas> clas_{};
  std::array<StatusCount, kNumPairs> moving_base_{};
  std::array<StatusCount, kNumAntennas> rtk_{};
};

}  // namespace adt::eval
