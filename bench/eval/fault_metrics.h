// Fault metrics of a run: for every injected fault, did each method notice it, how fast, for how
// long did it keep the factor out, and how wrong were heading, articulation and the control point
// while the fault lasted; on clean epochs, how often each method rejects or down-weights a good
// factor and how accurate it is.
//
// Faults are read from the GnssErrorTruth side stream (evaluation only), never inferred: every
// faulty measurement carries the fault id and kind the emulator stamped on it, and a span is the
// set of epochs and measurements carrying one id (a wrong fix at one antenna is one span over its
// three baselines; a common CLAS jump one span over the four CLAS antennas). Span labels:
//   clas_<i> (clas_wrong_fix), pair_<a>-<b> (pair_wrong_fix), clas_common (clas_jump_common),
//   antenna_<a> (antenna_wrong_fix), slip_<a> (antenna_slip), stale_base_<a> (stale_base, a =
//   the base), stuck_<i>, latency_<i>, clas_refix_<i>; <kind>_<id> otherwise.
// Dropouts make no span (there is nothing to detect: the factor is absent) but their epochs are
// not clean. A clean epoch has no stamped fault of any kind on any measurement (and no
// is_wrong_fix flag, for side streams written without fault ids).
// A method detects a span if its verdict for a factor carrying the span's id is kRejected or
// kDownWeighted at one or more epochs of the span. Time to detection = first such epoch - span
// start (0 = caught at the first faulty epoch). The false-flag rate counts rejected or
// down-weighted verdicts among the factors present (verdict not kAbsent) on clean epochs, the
// false-reject rate kRejected only (a robust kernel down-weighting ~5% of clean inliers at 2.8
// sigma is by design, a rejection is not).
//
// Usage:
//   eval::FaultMetricsAccumulator acc({"proposed", "proposed_robust"});
//   for (each epoch) acc.Add(truth, gnss, errors, {est_proposed, est_robust});
//   eval::FaultMetrics f = acc.Finish();
//   std::vector<std::pair<std::string, double>> flat; AppendFaultMetricKeys(f, &flat);
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"

namespace adt::eval {

enum class FaultTarget { kClas, kMovingBase, kClasCommon, kAntenna };

struct FaultSpan {
  FaultTarget target = FaultTarget::kClas;
  int index = 0;          // antenna 0..3 (kClas, kAntenna), pair 0..5 (kMovingBase), 0 (kClasCommon)
  std::string label;      // "clas_3", "pair_1-3", "antenna_2", ... (metric-key safe)
  std::uint32_t fault_id = 0;
  FaultKind kind = FaultKind::kNone;
  std::array<bool, kNumAntennas> clas{};  // measurements that carried the id at some epoch
  std::array<bool, kNumPairs> pairs{};
  double start_sec = 0.0;
  double end_sec = 0.0;   // time of the last faulty epoch
  std::size_t epochs = 0;
  double size_m = 0.0;    // |fault offset| at the first epoch
};

struct ErrorPeak {
  std::size_t count = 0;
  double max_abs = 0.0;
  double rms = 0.0;
};

// One method's response to one span.
struct FaultResponse {
  bool detected = false;
  double time_to_detection_sec = -1.0;  // -1 if not detected
  std::size_t flagged_epochs = 0;       // epochs with the faulty factor rejected or down-weighted
  std::size_t rejected_epochs = 0;      // epochs with it rejected
  double excluded_sec = 0.0;            // rejected_epochs * epoch interval
  ErrorPeak heading_deg;                // |error| against truth while the span is active
  ErrorPeak articulation_deg;
  ErrorPeak horizontal_m;               // control point, horizontal distance
};

struct CleanMetrics {
  std::size_t epochs = 0;
  std::size_t factors = 0;  // present factor verdicts (CLAS, RTK, moving base)
  std::size_t flagged = 0;  // rejected or down-weighted
  std::size_t rejected = 0;
  double false_flag_pct = 0.0;
  double false_reject_pct = 0.0;
  ErrorPeak heading_deg;
  ErrorPeak articulation_deg;
  ErrorPeak horizontal_m;
};

struct MethodFaultSummary {
  std::string method;
  std::size_t spans = 0;
  std::size_t detected = 0;
  double detected_pct = 0.0;                  // 100 * detected / spans (0 if no spans)
  double mean_time_to_detection_sec = -1.0;   // over detected spans
  double excluded_pct = 0.0;                  // rejected epochs / faulty epochs of all spans
  ErrorPeak heading_deg;                      // pooled over all faulty epochs
  ErrorPeak articulation_deg;
  ErrorPeak horizontal_m;
  CleanMetrics clean;
};

struct FaultMetrics {
  std::vector<std::string> methods;
  double epoch_interval_sec = 0.0;
  std::vector<FaultSpan> spans;                        // in order of start, then label
  std::vector<std::vector<FaultResponse>> responses;   // [span][method]
  std::vector<MethodFaultSummary> summary;             // [method]
};

class FaultMetricsAccumulator {
 public:
  explicit FaultMetricsAccumulator(std::vector<std::string> methods);
  // One epoch; per_method in the constructor's order (ADT_CHECK on the size).
  void Add(const TruthSample& truth, const GnssEpoch& gnss, const GnssErrorTruth& errors,
           const std::vector<StateEstimate>& per_method);
  FaultMetrics Finish() const;

 private:
  struct PeakSum {
    std::size_t count = 0;
    double max_abs = 0.0;
    double sum_sq = 0.0;
    void Add(double v);
    ErrorPeak Get() const;
  };
  struct Response {
    FaultResponse r;
    PeakSum heading, articulation, horizontal;
  };
  struct Clean {
    std::size_t epochs = 0, factors = 0, flagged = 0, rejected = 0;
    PeakSum heading, articulation, horizontal;
  };

  std::vector<std::string> methods_;
  std::vector<FaultSpan> spans_;
  std::vector<std::vector<Response>> responses_;
  std::vector<Clean> clean_;
  std::vector<Response> pooled_;
  std::map<std::uint32_t, std::size_t> span_of_id_;
  double last_t_sec_ = 0.0;
  double interval_sec_ = 0.0;
  std::size_t epochs_ = 0;
};

// Metric keys (appended in a fixed order), for metric_keys.cc and regression criteria:
//   faults.spans
//   faults.<method>.{detected_pct, mean_time_to_detection_sec, excluded_pct}
//   faults.<method>.{heading_deg, articulation_deg, horizontal_m}.{max, rms}        (faulty epochs)
//   faults.<method>.clean.{false_flag_pct, false_reject_pct}
//   faults.<method>.clean.{heading_deg, articulation_deg, horizontal_m}.rms
//   faults.<method>.<label>.{spans, detected_pct, time_to_detection_sec, heading_deg.max,
//                            articulation_deg.max, horizontal_m.max}   per faulty factor label
// time_to_detection_sec of a label is the largest over its spans (-1 if one was missed).
void AppendFaultMetricKeys(const FaultMetrics& metrics, std::vector<std::pair<std::string, double>>* out);
// The same content as a JSON object (for metrics.json or a separate faults.json).
std::string FaultMetricsJson(const FaultMetrics& metrics);

}  // namespace adt::eval
