// Metrics as flat named numbers ("truth.proposed.heading_deg.rms", "inputs.clas_all.fix_pct"), the
// vocabulary shared by sweep summaries, regression criteria and expected outcomes.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "bench/eval/fault_metrics.h"
#include "bench/eval/metrics.h"

namespace adt::bench {

using FlatMetrics = std::vector<std::pair<std::string, double>>;

// Every number of `metrics`, in a fixed order. Keys:
//   <reference>.<method>.<quantity>.<stat>   reference: truth | ref (against rtk_reference)
//       quantity: heading_deg articulation_deg east_m north_m up_m horizontal_m position_3d_m
//       stat: count mean std rms p50 p95 max availability_pct
//   truth.<method>.<heading|articulation|control_point>_nees.<mean|inside_95_pct>
//   inputs.<clas_all|moving_base_all|rtk_all>.<none|single|float|fix>_pct
//   epochs
//   faults.<method>...                       (with `faults`: see eval::AppendFaultMetricKeys)
FlatMetrics FlattenMetrics(const eval::Metrics& metrics, const eval::FaultMetrics* faults = nullptr);
// The value of `key` in `flat`; false if absent.
bool FindMetric(const FlatMetrics& flat, const std::string& key, double* value);

}  // namespace adt::bench
