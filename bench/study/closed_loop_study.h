// `adtbench study ambiguity --closed-loop`: the road consequences of the ambiguity failures. For
// every fault scenario and seed, the truck is driven once open loop (the follower on truth) and
// once per defence closed loop on that defence's estimate (control.feedback), each run
// estimating with that one method; the table puts the road metrics (bench/eval/road_metrics.h)
// side by side, with the cross-track peak inside the fault window (first faulty epoch to 10 s
// after the last), where a failure shows on the road.
//
// Usage (from study.cc):
//   std::string md = ClosedLoopStudySection(files, defences, seeds, scratch_dir, cancel, &flat);
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "estimator/estimator_options.h"

namespace adt::bench {

// Seconds after the last faulty epoch that still count as the fault's window on the road.
inline constexpr double kFaultWindowTailSec = 10.0;

// The markdown section (tables per scenario) and flat keys
// closed_loop.<scenario>.<open|defence>.<metric> (mean over seeds) appended to `flat`.
std::string ClosedLoopStudySection(const std::vector<std::filesystem::path>& scenario_files,
                                   const std::vector<est::MethodOptions>& defences, int seeds,
                                   const std::string& scratch_dir, const std::atomic<bool>* cancel,
                                   std::vector<std::pair<std::string, double>>* flat);

}  // namespace adt::bench
