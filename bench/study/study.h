// `adtbench study ambiguity`: the robustness study of ambiguity failures (issue 7). Runs the
// fault scenarios of scenarios/robustness/ once each (truck + GNSS emulation) and estimates every
// epoch with each defence configuration side by side, so all defences see identical data. Writes
// report.md (tables of detection, delay, exclusion and errors per fault and defence; clean-data
// false rejections and accuracy; the findings) and figures: error vs wrong-fix rate per defence,
// ROC curves over the gate's / checks' false-alarm thresholds, a timeline of one fault.
//
// Usage:
//   adt::bench::StudyArgs args;  args.out_dir = "results/study";  args.quick = true;
//   int rc = adt::bench::CommandStudy(args, &cancel_flag);   // 0 ok, 1 failure, 130 cancelled
#pragma once

#include <atomic>
#include <string>

namespace adt::bench {

struct StudyArgs {
  std::string study = "ambiguity";                   // the only study so far
  std::string out_dir = "results/study_ambiguity";   // report.md, study.json, plots/*.png
  std::string scenario_dir = "scenarios/robustness";  // the fault scenarios
  bool quick = false;                                // CI size: shorter clean run, fewer rates/seeds
};

// Runs the study; prints a one-line summary per scenario to stdout. Returns the exit code:
// 0 done, 1 failed (message on stderr), 130 cancelled.
int CommandStudy(const StudyArgs& args, const std::atomic<bool>* cancel);

}  // namespace adt::bench
