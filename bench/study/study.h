// `adtbench study ambiguity`: the robustness study of ambiguity failures. Runs every fault scenario
// found in the scenario directory (files with a `base:` key are sweeps and skipped; clean.yaml and
// random_wrong_fix.yaml feed the clean-data, rate and ROC sections) over N seeds each, through the
// bench's epoch loop (RunScenario), with each defence configuration estimating the same epochs.
// Writes report.md (cells: mean [95 % interval] over the seeds; findings generated from paired
// 95 % intervals of defence minus no defence, covering heading, articulation and control point,
// listing every case where a defence is worse than none), study.json (mean, n, ci95_lo/hi per key)
// and figures: error vs wrong-fix rate, ROC over the false-alarm thresholds, a timeline of one fault.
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
  bool closed_loop = false;  // instead: the road metrics closed loop beside open loop (closed_loop_study.h)
  int seeds = 0;  // seeds per scenario; 0 = 10 (3 with quick). 10 seeds put the paired 95 % interval
                  // of a difference at about +-0.7 sigma of the seed-to-seed spread
};

// Runs the study; prints a one-line summary per scenario to stdout. Returns the exit code:
// 0 done, 1 failed (message on stderr), 130 cancelled.
int CommandStudy(const StudyArgs& args, const std::atomic<bool>* cancel);

}  // namespace adt::bench
